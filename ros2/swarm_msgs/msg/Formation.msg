# swarm_msgs/Formation: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
uint64 revision
string<=64 name  # e.g. "delta", "line", "custom"
uint32[<=4096] member_ids  # vehicles in the formation; bound = kVehiclesMax
uint32 leader_id  # the vehicle with L_1gd = 0 (eq. 21 note)
FormationEdge[<=32768] edges  # bound = kFormationEdgesMax
float64 gain_k  # K_ij of eq. (17), dimensionless (N/A: force is m)
float64 gain_b  # b_ij of eq. (17), m; |f_ij| <= K b
float64 collision_avoidance_distance  # m: any pair closer than this repels
