# Every scenario as it loaded before scenarios were composed (each file flat, with its
# ground and robot; the valve trials built by mutating the loaded scenario), at commit bcc815d.
# Only what differs from a Scenario's defaults. tests/test_scenarios.py checks that the composed
# files (include: atlas_on_ground, trials from overrides) load to exactly this.
block:
  name: block
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: block, file: 'package://drake_director_models/world/block.sdf'}
  - add_weld:
      parent: world
      child: block::block
      X_PC:
        translation: [0.45, 0.0, 0.0]
  description: Flat ground with a 15 cm block 0.25 m ahead.
door:
  name: door
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: door, file: 'package://drake_director_models/world/door.sdf'}
  - add_weld:
      parent: world
      child: door::door_frame
      X_PC:
        translation: [1.5, 0.1, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 180.0]
  # Changed since (the world, not its composition): the door's latch and its description.
  description: A latched door in a wall 1.5 m ahead, closed; press its handle, push it open and walk through.
  mechanisms:
    latches:
    - {model: door, hinge: hinge, handle: handle_joint, unlatch_deg: 45.0, throw_deg: 1.5, closed_deg: 0.0, opens: -1,
       stiffness: 20000.0, damping: 200.0}
    tethers: []
drill:
  name: drill
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: table, file: 'package://drake_director_models/world/table.sdf'}
  - add_weld:
      parent: world
      child: table::table
      X_PC:
        translation: [2.2, 0.0, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 10.0]
  - add_model: {name: drill, file: 'package://drake_director_models/world/drill.sdf'}
  - add_weld:
      parent: table::table
      child: drill::drill
      X_PC:
        translation: [-0.1, 0.15, 0.75]
        rotation: !Rpy
          deg: [0.0, 0.0, 130.0]
  description: A drill standing on a table 2.2 m ahead (in the head camera's view).
egress:
  name: egress
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: platform, file: 'package://drake_director_models/world/platform.sdf'}
  - add_weld:
      parent: world
      child: platform::platform
      X_PC:
        translation: [0.3, 0.0, 0.2]
        rotation: !Rpy
          deg: [0.0, 0.0, 180.0]
  robot_pose:
    translation: [0.0, 0.0, 0.2]
  description: Standing on a 0.2 m running board, facing its edge.
empty:
  name: empty
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  description: Flat ground.
stairs:
  name: stairs
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: stairs, file: 'package://drake_director_models/world/stairs.sdf'}
  - add_weld:
      parent: world
      child: stairs::stairs
      X_PC:
        translation: [0.6, 0.0, 0.0]
  description: Four stairs starting 0.6 m ahead.
terrain:
  name: terrain
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: terrain_block_1, file: 'package://drake_director_models/world/terrain_block.sdf'}
  - add_weld:
      parent: world
      child: terrain_block_1::terrain_block
      X_PC:
        translation: [1.2, 0.3, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 10.0]
  - add_model: {name: terrain_block_2, file: 'package://drake_director_models/world/terrain_block.sdf'}
  - add_weld:
      parent: world
      child: terrain_block_2::terrain_block
      X_PC:
        translation: [1.3, -0.4, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, -25.0]
  - add_model: {name: terrain_block_3, file: 'package://drake_director_models/world/terrain_block.sdf'}
  - add_weld:
      parent: world
      child: terrain_block_3::terrain_block
      X_PC:
        translation: [1.9, 0.0, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 40.0]
  - add_model: {name: terrain_block_4, file: 'package://drake_director_models/world/terrain_block.sdf'}
  - add_weld:
      parent: world
      child: terrain_block_4::terrain_block
      X_PC:
        translation: [2.4, 0.5, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 0.0]
  - add_model: {name: terrain_block_5, file: 'package://drake_director_models/world/terrain_block.sdf'}
  - add_weld:
      parent: world
      child: terrain_block_5::terrain_block
      X_PC:
        translation: [2.5, -0.5, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 15.0]
  description: Five terrain blocks 1.2-2.5 m ahead.
valve:
  name: valve
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: wall, file: 'package://drake_director_models/world/wall.sdf'}
  - add_weld:
      parent: world
      child: wall::wall
      X_PC:
        translation: [2.2, 0.0, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 180.0]
  - add_model: {name: valve, file: 'package://drake_director_models/world/valve.sdf'}
  - add_weld:
      parent: wall::wall
      child: valve::mount
      X_PC:
        translation: [0.0, -0.15, 1.1]
        rotation: !Rpy
          deg: [0.0, 90.0, 0.0]
  description: Wall 2.2 m ahead with a valve wheel in the head camera's view; walk to it and turn it.
valve trial 1:
  name: valve (trial 1)
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: wall, file: 'package://drake_director_models/world/wall.sdf'}
  - add_weld:
      parent: world
      child: wall::wall
      X_PC:
        translation: [2.2094572997602056, 0.0, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 197.94597788548975]
  - add_model: {name: valve, file: 'package://drake_director_models/world/valve.sdf'}
  - add_weld:
      parent: wall::wall
      child: valve::mount
      X_PC:
        translation: [0.0, -0.2841004267521413, 0.9932478838158901]
        rotation: !Rpy
          deg: [0.0, 90.0, 0.0]
  sensors:
    lidar: {range_noise: 0.004559157260052427, seed: 1}
  description: 'valve trial 1: wall 2.21 m ahead, yaw +17.9 deg, valve 0.99 m high, +0.27 m lateral'
valve trial 3:
  name: valve (trial 3)
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: wall, file: 'package://drake_director_models/world/wall.sdf'}
  - add_weld:
      parent: world
      child: wall::wall
      X_PC:
        translation: [1.8685193337148995, 0.0, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 183.2864814425747]
  - add_model: {name: valve, file: 'package://drake_director_models/world/valve.sdf'}
  - add_weld:
      parent: wall::wall
      child: valve::mount
      X_PC:
        translation: [0.0, 0.15817383336729376, 1.190382339561919]
        rotation: !Rpy
          deg: [0.0, 90.0, 0.0]
  sensors:
    lidar: {range_noise: 0.003470643211201996, seed: 3}
  description: 'valve trial 3: wall 1.87 m ahead, yaw +3.3 deg, valve 1.19 m high, -0.16 m lateral'
valve trial 4:
  name: valve (trial 4)
  robot: package://drake_director_models/atlas/robot.yaml
  directives:
  - add_model: {name: ground, file: 'package://drake_director_models/world/ground.sdf'}
  - add_weld: {parent: world, child: 'ground::ground'}
  - add_model: {name: wall, file: 'package://drake_director_models/world/wall.sdf'}
  - add_weld:
      parent: world
      child: wall::wall
      X_PC:
        translation: [2.554444884457894, 0.0, 0.0]
        rotation: !Rpy
          deg: [0.0, 0.0, 163.23344095582408]
  - add_model: {name: valve, file: 'package://drake_director_models/world/valve.sdf'}
  - add_weld:
      parent: wall::wall
      child: valve::mount
      X_PC:
        translation: [0.0, -0.00709829416237505, 1.2428731117123113]
        rotation: !Rpy
          deg: [0.0, 90.0, 0.0]
  sensors:
    lidar: {range_noise: 0.0060367791599751485, seed: 4}
  description: 'valve trial 4: wall 2.55 m ahead, yaw -16.8 deg, valve 1.24 m high, +0.01 m lateral'
