# swarm_msgs/VehicleState: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.
# The field comments are the IDL's (units, frames, equation numbers).
# mode: IDL enum VehicleMode (an XCDR1 enum is 32 bits)
uint32 VEHICLE_WAITING=0
uint32 VEHICLE_ACTIVE=1
uint32 VEHICLE_FAILSAFE=2
uint32 vehicle_id  # 1-based id from the scenario; 0 is never a vehicle
Vec3 position  # m, inertial frame
Vec3 velocity  # m/s, inertial frame
Vec3 euler  # rad: x = phi (roll), y = theta (pitch), z = psi (yaw)
Vec3 euler_rates  # rad/s: d/dt of (phi, theta, psi), the model's (5)-(7)
uint32 mode
