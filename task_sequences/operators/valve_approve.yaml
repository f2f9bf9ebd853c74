# The valve sequence with the automatic fit: the operator only approves.
#   drake-director run valve --operator task_sequences/operators/valve_approve.yaml --trial 1
name: approving operator
params: {hand: left, turn_angle: 360, auto_fit: true}
default: accept
