# swarm_msgs/ControlCommand: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint32 vehicle_id
uint64 sequence_number  # per-agent counter, +1 per published command
uint64 state_tick  # VehicleView.tick this command answers (latency, lockstep)
int64 state_wall_stamp_ns  # VehicleView.wall_stamp_ns it answers, copied back
float64 thrust  # N, u of eqs. (2)-(4), (27); >= 0
float64 tau_theta  # rad/s^2, pitch input of eq. (6), (49)
float64 tau_phi  # rad/s^2, roll input of eq. (7), (57)
float64 tau_psi  # rad/s^2, yaw input of eq. (5), (28)
bool not_commanding
