# swarm_msgs/FormationEdge: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint32 id_i
uint32 id_j
float64 distance  # m, > 0
