# Atlas on flat ground and nothing else.
name: empty
description: Flat ground.
robot: package://drake_director_models/atlas/robot.yaml
base: floating
directives:
  - add_model:
      name: ground
      file: package://drake_director_models/world/ground.sdf
  - add_weld:
      parent: world
      child: ground::ground
