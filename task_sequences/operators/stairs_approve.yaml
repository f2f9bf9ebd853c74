# The stairs sequence with every fit and plan approved as it comes.
#   drake-director run stairs --operator task_sequences/operators/stairs_approve.yaml --trial 1
name: approving operator
default: accept
