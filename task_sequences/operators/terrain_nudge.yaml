# The terrain sequence; the first fit's highest block is nudged 1 cm toward
# the robot (as an operator squaring a fit with the cloud), the rest approved.
#   drake-director run terrain --operator task_sequences/operators/terrain_nudge.yaml --trial 1
name: nudging operator
default: accept
prompts:
  - match: "Are the fitted support surfaces"
    nudge: {affordance: surface, xyz: [-0.01, 0.0, 0.0]}
    answer: accept
    times: 1
pauses:
  # A foot landed off its foothold: the plan stopped with the robot on its
  # feet; continuing refits from there and plans the recovery step.
  - match: "landed .* from its planned foothold"
    resume: true
    times: 2
