# swarm_msgs/NeighbourState: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
VehicleState state
uint64 state_tick  # the tick this state is from (<= the view's tick)
