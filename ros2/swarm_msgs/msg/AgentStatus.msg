# swarm_msgs/AgentStatus: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint32 vehicle_id
uint64 state_tick  # tick of the view the cycle used
float64 sim_time  # s
Vec3 force  # total F_i of eq. (26), m (x, y; z unused = 0)
Vec3 formation_force  # sum_j f_ij, m
Vec3 goal_force  # f_ig, m
Vec3 obstacle_force  # F_rep, m (clamped)
float64 thrust  # N, the command's u (eq. 27)
float64 tau_theta  # rad/s^2, the command's pitch input (eq. 49; Fig. 9)
float64 tau_phi  # rad/s^2, the command's roll input (eq. 57; Fig. 9)
float64 tau_psi  # rad/s^2, the command's yaw input (eq. 28)
FormationEdge[<=64] formation_errors  # per neighbour: distance = L_ijd - L_ij, m (eq. 16)
float64 loop_period  # s of wall time since the previous cycle
uint64 overruns  # cycles that missed their deadline since start
float64 state_age  # s of wall time from view publication to use
uint32 neighbours_lost  # formation neighbours ignored for stale or missing state
uint64 samples_rejected  # mission samples that failed validation
bool failsafe_hold  # true: inputs stale, the agent stops commanding; the simulator brakes the vehicle to a hover once its last command is older than the command timeout
