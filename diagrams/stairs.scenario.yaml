# The DRC Finals stairs: a flight of 4 steps (0.2 m rise, 0.28 m run, 1.1 m
# wide; the fourth riser onto a 1.2 m deep landing) with a handrail on the
# left, starting 0.6 m ahead. The flight's frame stairs::origin is on the
# ground at the middle of the first riser, x up the flight; each tread
# (stair_step_K) and the landing is welded at the pose of its top's centre,
# so a weld is its ground truth (experiments/course_truth.py). The handrail:
# posts (their tops) and rails (their lower ends, x along them).
include: atlas_on_ground
name: stairs
description: Four 0.2 m steps with a handrail on the left, starting 0.6 m ahead; climb to the landing.
base: floating
# `--trial SEED`: the flight's rise, distance, offset and yaw (experiments/courses.py).
trials: drake_director.experiments.courses:stairs_trial_overrides
directives:
  - add_model:
      name: stairs
      file: package://drake_director_models/world/course_origin.sdf
  - add_weld:
      parent: world
      child: stairs::origin
      X_PC:
        translation: [0.6, 0.0, 0.0]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: stair_step_1
      file: package://drake_director_models/world/stair_step.sdf
  - add_weld:
      parent: stairs::origin
      child: stair_step_1::stair_step
      X_PC:
        translation: [0.14, 0.0, 0.2]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: stair_step_2
      file: package://drake_director_models/world/stair_step.sdf
  - add_weld:
      parent: stairs::origin
      child: stair_step_2::stair_step
      X_PC:
        translation: [0.42, 0.0, 0.4]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: stair_step_3
      file: package://drake_director_models/world/stair_step.sdf
  - add_weld:
      parent: stairs::origin
      child: stair_step_3::stair_step
      X_PC:
        translation: [0.7, 0.0, 0.6]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: stair_landing
      file: package://drake_director_models/world/stair_landing.sdf
  - add_weld:
      parent: stairs::origin
      child: stair_landing::stair_landing
      X_PC:
        translation: [1.44, 0.0, 0.8]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: handrail_post_1
      file: package://drake_director_models/world/handrail_post.sdf
  - add_weld:
      parent: stairs::origin
      child: handrail_post_1::handrail_post
      X_PC:
        translation: [0.0263, 0.61, 1.1188]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: handrail_post_2
      file: package://drake_director_models/world/handrail_post.sdf
  - add_weld:
      parent: stairs::origin
      child: handrail_post_2::handrail_post
      X_PC:
        translation: [0.84, 0.61, 1.7]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: handrail_post_3
      file: package://drake_director_models/world/handrail_post.sdf
  - add_weld:
      parent: stairs::origin
      child: handrail_post_3::handrail_post
      X_PC:
        translation: [1.84, 0.61, 1.7]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: handrail_rail_1
      file: package://drake_director_models/world/handrail_rail.sdf
  - add_weld:
      parent: stairs::origin
      child: handrail_rail_1::handrail_rail
      X_PC:
        translation: [0.0263, 0.61, 1.1188]
        rotation: !Rpy { deg: [0.0, -35.5377, 0.0] }
  - add_model:
      name: handrail_rail_2
      file: package://drake_director_models/world/handrail_rail.sdf
  - add_weld:
      parent: stairs::origin
      child: handrail_rail_2::handrail_rail
      X_PC:
        translation: [0.84, 0.61, 1.7]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
