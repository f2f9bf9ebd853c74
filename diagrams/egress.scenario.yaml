# Vehicle egress: the robot stands on the vehicle's running board, 0.2 m
# above the ground and 0.3 m behind its front edge, facing out, the vehicle's
# body and roll cage behind it; it steps off and walks clear. The vehicle's
# frame vehicle::vehicle is on the ground below the middle of the board's
# edge, x into the vehicle; the board (platform::platform, the middle of its
# top front edge: the platform affordance's frame) is welded to it at its
# height. Ground truth: experiments/course_truth.py.
include: atlas_on_ground
name: egress
description: Standing on a vehicle's 0.2 m running board, facing its edge; step off and walk clear.
base: floating
# `--trial SEED`: the board's height, the edge's distance and yaw, the stance along it (experiments/courses.py).
trials: drake_director.experiments.courses:egress_trial_overrides
robot_pose:
  translation: [0.0, 0.0, 0.2]
directives:
  - add_model:
      name: vehicle
      file: package://drake_director_models/world/vehicle.sdf
  - add_weld:
      parent: world
      child: vehicle::vehicle
      X_PC:
        translation: [0.3, 0.0, 0.0]
        rotation: !Rpy { deg: [0.0, 0.0, 180.0] }
  - add_model:
      name: platform
      file: package://drake_director_models/world/platform.sdf
  - add_weld:
      parent: vehicle::vehicle
      child: platform::platform
      X_PC:
        translation: [0.0, 0.0, 0.2]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
