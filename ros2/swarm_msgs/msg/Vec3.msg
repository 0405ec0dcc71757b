# swarm_msgs/Vec3: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
float64 x  # m (or m/s, rad, rad/s: the field using it says)
float64 y
float64 z
