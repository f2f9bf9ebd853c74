# The surprise lever sequence: one click on the lever near its pivot per fit; everything else approved.
#   drake-director run surprise_lever --operator task_sequences/operators/surprise_lever_approve.yaml --trial 1
name: approving operator
params: {hand: left}
default: accept
prompts:
  - match: "Click on the lever"
    clicks: lever
    answer: accept
