# The DRC's day-1 surprise task: a lever on a wall panel, to be pulled down
# past 45 degrees against its return spring. The wall stands 2.0 m ahead;
# move the lever by editing the X_PC of its weld: the pivot on the wall's
# front face (wall frame: x out of the face, y along it, z up from the floor).
# Ground truth: lever::lever_joint's angle (experiments/surprise_scenarios.py).
include: atlas_on_ground
name: surprise_lever
description: Wall 2.0 m ahead with a sprung lever on a panel; walk to it and pull it down past 45 degrees.
base: floating
# `--trial SEED`: a randomized trial (the wall's distance and yaw, the lever's height and offset; LIDAR noise).
trials: drake_director.experiments.surprise_scenarios:lever_trial_overrides
directives:
  - add_model:
      name: wall
      file: package://drake_director_models/world/wall.sdf
  - add_weld:
      parent: world
      child: wall::wall
      X_PC:
        translation: [2.0, 0.0, 0.0]
        rotation: !Rpy { deg: [0.0, 0.0, 180.0] }
  - add_model:
      name: lever
      file: package://drake_director_models/world/lever.sdf
  - add_weld:
      parent: wall::wall
      child: lever::panel
      X_PC:
        translation: [0.0, 0.1, 1.1]
