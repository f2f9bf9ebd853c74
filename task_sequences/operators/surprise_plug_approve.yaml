# The surprise plug sequence: one click on the plug and one on the empty socket per fit; everything else approved.
#   drake-director run surprise_plug --operator task_sequences/operators/surprise_plug_approve.yaml --trial 1
name: approving operator
params: {hand: left}
default: accept
prompts:
  - match: "Click on the plug"
    clicks: plug
    answer: accept
  - match: "Click on the empty socket"
    clicks: socket
    answer: accept
