# Footstep patterns on support surfaces, for this robot (the paper's
# pre-planned footsteps relative to fitted blocks, stairs and platforms).
#
# Steps are given in a surface's edge frame E: origin at the middle of the
# top edge the robot walks over, x across the edge into the surface, y along
# it, z up (a platform affordance's frame; for a box, its top edge facing the
# robot). `x` places the sole frame across the edge and `y` to the robot's
# left; `level: surface` puts it on the top (z of E), `level: ground` at the
# foot of the surface (z of E minus its height). `facing: +x` walks into the surface, `-x` off it. `approach` is
# where the point between the soles stands before the first step (on the
# ground, facing E's +x), walked to first when the robot is not there.
patterns:
  step_up:
    doc: Up onto a block or step from in front of its edge, both feet on top.
    approach: [-0.21, 0.0]
    facing: +x
    swing_height: 0.1
    step_duration: 1.0
    transfer_duration: 0.8
    steps:
      - {side: left, x: 0.16, y: 0.11, level: surface}
      - {side: right, x: 0.16, y: -0.11, level: surface}
  step_off:
    doc: Off a platform over its edge (the robot stands on it facing the edge), toes overhanging.
    facing: -x
    swing_height: 0.1
    step_duration: 1.0
    transfer_duration: 0.8
    steps:
      - {side: left, x: -0.18, y: 0.11, level: ground}
      - {side: right, x: -0.18, y: -0.11, level: ground}
