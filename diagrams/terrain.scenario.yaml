# The DRC Finals terrain: a field of cinder blocks 4 rows deep and 3 wide
# (0.4 x 0.4 m tops on a 0.405 m grid, 0.15 m high at their centres), flat
# and tilted up to 15 degrees in a pattern, to cross from flat ground to flat
# ground. The field's frame terrain::origin is on the ground at the middle of
# its near edge, x across it; each cell is welded at the pose of its top's
# centre (z its normal) in that frame, so a weld is the cell's ground truth
# (experiments/course_truth.py). Cells: terrain_cell_ROW_COL, row 1 the
# nearest, column 1 on the robot's right. As written: ridges of 15 degrees
# 0.75 m ahead (TerrainTrial.nominal()).
include: atlas_on_ground
name: terrain
description: A 4 x 3 field of cinder blocks in 15 degree ridges 0.75 m ahead; cross it to the ground beyond.
base: floating
# `--trial SEED`: the field's distance, offset, yaw, pattern, tilts and heights (experiments/courses.py).
trials: drake_director.experiments.courses:terrain_trial_overrides
directives:
  - add_model:
      name: terrain
      file: package://drake_director_models/world/course_origin.sdf
  - add_weld:
      parent: world
      child: terrain::origin
      X_PC:
        translation: [0.75, 0.0, 0.0]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_model:
      name: terrain_cell_1_1
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_1_1::terrain_cell
      X_PC:
        translation: [0.2025, -0.405, 0.15]
        rotation: !Rpy { deg: [0.0, -15.0, 0.0] }
  - add_model:
      name: terrain_cell_1_2
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_1_2::terrain_cell
      X_PC:
        translation: [0.2025, 0.0, 0.15]
        rotation: !Rpy { deg: [0.0, -15.0, 0.0] }
  - add_model:
      name: terrain_cell_1_3
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_1_3::terrain_cell
      X_PC:
        translation: [0.2025, 0.405, 0.15]
        rotation: !Rpy { deg: [0.0, -15.0, 0.0] }
  - add_model:
      name: terrain_cell_2_1
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_2_1::terrain_cell
      X_PC:
        translation: [0.6075, -0.405, 0.15]
        rotation: !Rpy { deg: [0.0, 15.0, 0.0] }
  - add_model:
      name: terrain_cell_2_2
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_2_2::terrain_cell
      X_PC:
        translation: [0.6075, 0.0, 0.15]
        rotation: !Rpy { deg: [0.0, 15.0, 0.0] }
  - add_model:
      name: terrain_cell_2_3
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_2_3::terrain_cell
      X_PC:
        translation: [0.6075, 0.405, 0.15]
        rotation: !Rpy { deg: [0.0, 15.0, 0.0] }
  - add_model:
      name: terrain_cell_3_1
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_3_1::terrain_cell
      X_PC:
        translation: [1.0125, -0.405, 0.15]
        rotation: !Rpy { deg: [0.0, -15.0, 0.0] }
  - add_model:
      name: terrain_cell_3_2
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_3_2::terrain_cell
      X_PC:
        translation: [1.0125, 0.0, 0.15]
        rotation: !Rpy { deg: [0.0, -15.0, 0.0] }
  - add_model:
      name: terrain_cell_3_3
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_3_3::terrain_cell
      X_PC:
        translation: [1.0125, 0.405, 0.15]
        rotation: !Rpy { deg: [0.0, -15.0, 0.0] }
  - add_model:
      name: terrain_cell_4_1
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_4_1::terrain_cell
      X_PC:
        translation: [1.4175, -0.405, 0.15]
        rotation: !Rpy { deg: [0.0, 15.0, 0.0] }
  - add_model:
      name: terrain_cell_4_2
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_4_2::terrain_cell
      X_PC:
        translation: [1.4175, 0.0, 0.15]
        rotation: !Rpy { deg: [0.0, 15.0, 0.0] }
  - add_model:
      name: terrain_cell_4_3
      file: package://drake_director_models/world/terrain_cell.sdf
  - add_weld:
      parent: terrain::origin
      child: terrain_cell_4_3::terrain_cell
      X_PC:
        translation: [1.4175, 0.405, 0.15]
        rotation: !Rpy { deg: [0.0, 15.0, 0.0] }
