# swarm_msgs/Goal: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint64 revision  # increases with every change of the mission item
float64 x  # m, goal position xi_g of eq. (20)
float64 y  # m
bool active  # false: no goal term (f_ig = 0), the formation just holds
