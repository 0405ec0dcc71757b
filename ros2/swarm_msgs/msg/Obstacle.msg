# swarm_msgs/Obstacle: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint32 obstacle_id  # user-chosen, unique within the set
float64 x  # m, centre
float64 y  # m
float64 radius  # m, > 0
