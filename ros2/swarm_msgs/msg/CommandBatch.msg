# swarm_msgs/CommandBatch: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
ControlCommand[<=4096] commands  # bound = kVehiclesMax
