# swarm_msgs/ObstacleSet: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
# last_action: IDL enum ObstacleAction (an XCDR1 enum is 32 bits)
uint32 OBSTACLE_ADD=0
uint32 OBSTACLE_MOVE=1
uint32 OBSTACLE_REMOVE=2
uint64 revision
uint32 last_action  # what changed to produce this revision (for logs)
uint32 last_obstacle_id  # which obstacle it changed (0: none / initial set)
Obstacle[<=256] obstacles  # bound = kObstaclesMax
