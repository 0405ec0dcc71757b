# swarm_msgs/VehicleView: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint64 tick  # as SwarmState.tick
float64 sim_time  # s, as SwarmState.sim_time
int64 wall_stamp_ns  # wall clock (CLOCK_REALTIME) at publication of this view, ns
bool lockstep  # as SwarmState.lockstep: the simulator waits for this vehicle's answer
uint32 world_epoch  # as SwarmState.world_epoch
uint64 formation_revision
uint64 goal_revision
uint64 obstacles_revision
float64 real_time_factor  # as SwarmState
uint64 late_ticks  # as SwarmState
uint64 slow_windows  # as SwarmState
VehicleState own
NeighbourState[<=4096] neighbours
uint32 neighbours_stale  # needed, but nothing within the agent's input timeout: left out
