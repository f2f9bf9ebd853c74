# The DRC's day-2 surprise task: a plug on a cable, seated in one socket on a
# wall, to be pulled out and pushed into a second socket 20 to 40 cm away.
# The wall stands 2.0 m ahead; the sockets' welds put their mouths on its
# front face (wall frame: x out of the face, y along it, z up from the
# floor). The plug starts seated in socket_a; its cable is tied to the wall
# below the sockets (from the plug's tail, 0.124 m behind its tip). The sockets' mouths stand 6.2 cm out of the wall (their
# depth and back). Ground truth: the plug's pose in each socket
# (experiments/surprise_scenarios.py: plug_truth).
include: atlas_on_ground
name: surprise_plug
description: Wall 2.0 m ahead with two sockets and a plug in the right one; move the plug to the left socket.
base: floating
# `--trial SEED`: a randomized trial (the wall's distance and yaw, the sockets' height, place and spacing; LIDAR noise).
trials: drake_director.experiments.surprise_scenarios:plug_trial_overrides
mechanisms:
  tethers:
    - {model: plug, body: plug, point: [-0.124, 0.0, 0.0], anchor: "wall::wall", anchor_point: [0.0, -0.15, 0.9],
       length: 0.6}
  # The sockets' spring contacts: a seated plug stays in; one pushed to within 8 mm of the bottom clicks in.
  detents:
    - {model: plug, body: plug, sockets: ["socket_a::socket", "socket_b::socket"], depth: 0.05, force: 15.0}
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
      name: socket_a
      file: package://drake_director_models/world/socket.sdf
  - add_weld:
      parent: wall::wall
      child: socket_a::socket
      X_PC:
        translation: [0.062, 0.0, 1.1]
  - add_model:
      name: socket_b
      file: package://drake_director_models/world/socket.sdf
  - add_weld:
      parent: wall::wall
      child: socket_b::socket
      X_PC:
        translation: [0.062, -0.3, 1.1]
  - add_model:
      name: plug
      file: package://drake_director_models/world/plug.sdf
      default_free_body_pose:
        plug:
          base_frame: socket_a::socket
          translation: [-0.049, 0.0, 0.0]
          rotation: !Rpy { deg: [0.0, 0.0, 180.0] }
