# The stairs sequence; the first fit's lowest tread is nudged 1 cm down
# before it is accepted, the rest approved.
#   drake-director run stairs --operator task_sequences/operators/stairs_nudge.yaml --trial 1
name: nudging operator
default: accept
prompts:
  - match: "Are the fitted support surfaces"
    nudge: {affordance: surface, xyz: [0.0, 0.0, -0.01]}
    answer: accept
    times: 1
