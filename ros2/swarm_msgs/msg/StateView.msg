# swarm_msgs/StateView: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint32 vehicle_id
bool has_state  # false: nothing has reached this agent yet
uint64 state_tick  # the earlier tick whose `vehicles` it acts on (<= tick);
bool fresh  # false: nothing new this tick (lost or still in flight)
