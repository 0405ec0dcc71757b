# swarm_msgs/WorldEvent: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
# kind: IDL enum WorldEventKind (an XCDR1 enum is 32 bits)
uint32 EVENT_COLLISION_VEHICLES=0
uint32 EVENT_COLLISION_OBSTACLE=1
uint32 EVENT_FAILSAFE_ENTER=2
uint32 EVENT_FAILSAFE_EXIT=3
uint32 EVENT_AGENT_LOST=4
uint32 EVENT_AGENT_JOINED=5
uint32 EVENT_OUT_OF_BOUNDS=6
uint32 EVENT_GROUND_IMPACT=7
uint32 kind
float64 sim_time  # s
uint32 vehicle_id
uint32 other_id  # second vehicle or obstacle id; 0 if none
float64 distance  # m: separation or clearance at the event; 0 if none
