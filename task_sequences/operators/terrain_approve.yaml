# The terrain sequence with every fit and plan approved as it comes.
#   drake-director run terrain --operator task_sequences/operators/terrain_approve.yaml --trial 1
name: approving operator
default: accept
