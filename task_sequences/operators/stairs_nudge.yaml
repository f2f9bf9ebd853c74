# The stairs sequence; the first fit's highest surface (the landing) is nudged 1 cm down
# before it is accepted, the rest approved.
#   drake-director run stairs --operator task_sequences/operators/stairs_nudge.yaml --trial 1
name: nudging operator
default: accept
prompts:
  - match: "Are the fitted support surfaces"
    nudge: {affordance: surface, xyz: [0.0, 0.0, -0.01]}
    answer: accept
    times: 1
pauses:
  # A foot landed off its foothold: the plan stopped with the robot on its
  # feet; continuing refits from there and plans the recovery step.
  - match: "landed .* from its planned foothold"
    resume: true
    times: 2
