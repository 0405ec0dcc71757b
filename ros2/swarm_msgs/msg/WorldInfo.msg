# swarm_msgs/WorldInfo: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
string<=64 scenario  # scenario name
uint32 world_epoch  # as in SwarmState
uint32[<=4096] vehicle_ids  # bound = kVehiclesMax
float64 x_min  # m, world limits
float64 x_max
float64 y_min
float64 y_max
float64 z_min
float64 z_max
float64 physics_rate_hz
float64 state_rate_hz
float64 command_timeout  # s
bool lockstep
