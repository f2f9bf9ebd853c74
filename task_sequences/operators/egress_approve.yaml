# The egress sequence with the board's fit and every plan approved.
#   drake-director run egress --operator task_sequences/operators/egress_approve.yaml --trial 1
name: approving operator
default: accept
