# swarm_msgs/SwarmState: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint64 tick  # state period counter, 0 at start; strictly increasing
float64 sim_time  # s of simulated time at this tick
int64 wall_stamp_ns  # wall clock (CLOCK_REALTIME) at publication, ns; for latency
bool lockstep  # true: the simulator waits for every live agent's
uint32 world_epoch  # random per sim_world start: a change tells agents the
uint64 formation_revision
uint64 goal_revision
uint64 obstacles_revision
float64 real_time_factor  # simulated s per wall s over the last >= 1 s of wall time (0: none yet)
uint64 late_ticks  # realtime: ticks so far that started > 1 period late (each one slipped the schedule)
uint64 slow_windows  # realtime: 1 s windows so far whose factor was < 0.95 x the requested one
VehicleState[<=4096] vehicles  # ascending vehicle_id; bound = kVehiclesMax
