# The DRC door task: a wall with a door 1.5 m ahead, hinged on its left
# (seen from the robot: its right), recessed in a 0.9 m frame, on a damped
# hinge, its lever handle on a return spring; the latch holds the door shut
# until the handle is pressed past 45 degrees. Ground truth: the pose of
# door::door (the door affordance's frame), the hinge and handle joints
# (experiments/door_scenarios.py: door_truth).
include: atlas_on_ground
name: door
description: A latched door in a wall 1.5 m ahead, closed; press its handle, push it open and walk through.
base: floating
# `--trial SEED`: a randomized trial (the door's distance, offset and yaw; LIDAR noise).
trials: drake_director.experiments.door_scenarios:trial_overrides
mechanisms:
  latches:
    - {model: door, hinge: hinge, handle: handle_joint, unlatch_deg: 45.0}
directives:
  - add_model:
      name: door
      file: package://drake_director_models/world/door.sdf
  - add_weld:
      parent: world
      child: door::door_frame
      X_PC:
        translation: [1.5, 0.1, 0.0]
        rotation: !Rpy { deg: [0.0, 0.0, 180.0] }
