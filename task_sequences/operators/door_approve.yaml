# The door sequence: one click on the door per fit; everything else approved.
#   drake-director run door --operator task_sequences/operators/door_approve.yaml --trial 1
name: approving operator
params: {hand: left}
default: accept
prompts:
  - match: "Click on the door"
    clicks: door
    answer: accept
