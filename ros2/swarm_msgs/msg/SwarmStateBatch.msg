# swarm_msgs/SwarmStateBatch: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint32 world_epoch  # as in every one of `states`
SwarmState[<=16] states  # bound = kStateBatchTicks
