# swarm_msgs/RecorderAck: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint32 world_epoch  # SwarmState.world_epoch of the tick
uint64 tick  # the newest SwarmState.tick it holds, every earlier one included
