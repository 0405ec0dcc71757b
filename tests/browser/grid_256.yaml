# Scale benchmark: 256 vehicles fly a sparse 16-column grid of
# spacing 2.0 m to a goal 6 m ahead and 4 m left of the leader's start.
# Written by bench/make_grid_scenarios.py (seed 20240869): starts on a
# 2.6 m lattice with +-0.3 m jitter, closest pair 2.04 m apart.
name: grid_256
description: "256 vehicles, sparse grid of spacing 2.0 m, goal (25.51, -15.52)"

world:
  limits: {x: [-62, 62], y: [-62, 62], z: [0, 20]}
  physics_rate_hz: 1000
  state_rate_hz: 100
  command_timeout_s: 0.5
  collision_distance_m: 0.3

vehicle: {mass_kg: 1.0, gravity_mps2: 9.81}

vehicles:
  - {id: 1, position: [19.505, -19.517, 0.0]}
  - {id: 2, position: [19.202, -16.767, 0.0]}
  - {id: 3, position: [19.759, -14.421, 0.0]}
  - {id: 4, position: [19.404, -11.502, 0.0]}
  - {id: 5, position: [19.671, -8.822, 0.0]}
  - {id: 6, position: [19.544, -6.743, 0.0]}
  - {id: 7, position: [19.559, -3.923, 0.0]}
  - {id: 8, position: [19.585, -1.227, 0.0]}
  - {id: 9, position: [19.362, 1.392, 0.0]}
  - {id: 10, position: [19.693, 4.013, 0.0]}
  - {id: 11, position: [19.255, 6.352, 0.0]}
  - {id: 12, position: [19.751, 9.104, 0.0]}
  - {id: 13, position: [19.729, 11.650, 0.0]}
  - {id: 14, position: [19.724, 14.411, 0.0]}
  - {id: 15, position: [19.335, 16.903, 0.0]}
  - {id: 16, position: [19.281, 19.653, 0.0]}
  - {id: 17, position: [16.858, -19.360, 0.0]}
  - {id: 18, position: [17.101, -16.753, 0.0]}
  - {id: 19, position: [17.032, -14.161, 0.0]}
  - {id: 20, position: [16.640, -11.852, 0.0]}
  - {id: 21, position: [16.786, -9.220, 0.0]}
  - {id: 22, position: [16.921, -6.403, 0.0]}
  - {id: 23, position: [16.855, -4.053, 0.0]}
  - {id: 24, position: [17.136, -1.440, 0.0]}
  - {id: 25, position: [17.039, 1.521, 0.0]}
  - {id: 26, position: [16.801, 3.864, 0.0]}
  - {id: 27, position: [17.185, 6.283, 0.0]}
  - {id: 28, position: [17.097, 9.338, 0.0]}
  - {id: 29, position: [17.093, 11.961, 0.0]}
  - {id: 30, position: [16.662, 14.544, 0.0]}
  - {id: 31, position: [16.685, 16.879, 0.0]}
  - {id: 32, position: [16.612, 19.286, 0.0]}
  - {id: 33, position: [14.400, -19.630, 0.0]}
  - {id: 34, position: [14.197, -16.685, 0.0]}
  - {id: 35, position: [14.542, -14.052, 0.0]}
  - {id: 36, position: [14.551, -11.516, 0.0]}
  - {id: 37, position: [14.263, -9.135, 0.0]}
  - {id: 38, position: [14.123, -6.695, 0.0]}
  - {id: 39, position: [14.166, -3.953, 0.0]}
  - {id: 40, position: [14.574, -1.553, 0.0]}
  - {id: 41, position: [14.472, 1.176, 0.0]}
  - {id: 42, position: [14.083, 3.682, 0.0]}
  - {id: 43, position: [14.081, 6.290, 0.0]}
  - {id: 44, position: [14.260, 9.034, 0.0]}
  - {id: 45, position: [14.098, 11.801, 0.0]}
  - {id: 46, position: [14.492, 14.146, 0.0]}
  - {id: 47, position: [14.014, 16.803, 0.0]}
  - {id: 48, position: [14.460, 19.418, 0.0]}
  - {id: 49, position: [11.757, -19.725, 0.0]}
  - {id: 50, position: [11.628, -16.770, 0.0]}
  - {id: 51, position: [11.547, -14.092, 0.0]}
  - {id: 52, position: [11.448, -11.667, 0.0]}
  - {id: 53, position: [11.813, -9.139, 0.0]}
  - {id: 54, position: [11.455, -6.519, 0.0]}
  - {id: 55, position: [11.400, -4.049, 0.0]}
  - {id: 56, position: [11.848, -1.236, 0.0]}
  - {id: 57, position: [11.940, 1.410, 0.0]}
  - {id: 58, position: [11.699, 3.769, 0.0]}
  - {id: 59, position: [11.737, 6.214, 0.0]}
  - {id: 60, position: [11.851, 8.964, 0.0]}
  - {id: 61, position: [11.467, 11.401, 0.0]}
  - {id: 62, position: [11.493, 14.540, 0.0]}
  - {id: 63, position: [11.708, 16.811, 0.0]}
  - {id: 64, position: [11.498, 19.571, 0.0]}
  - {id: 65, position: [9.236, -19.527, 0.0]}
  - {id: 66, position: [9.031, -17.184, 0.0]}
  - {id: 67, position: [9.223, -14.512, 0.0]}
  - {id: 68, position: [9.008, -11.831, 0.0]}
  - {id: 69, position: [8.864, -8.954, 0.0]}
  - {id: 70, position: [9.273, -6.376, 0.0]}
  - {id: 71, position: [9.018, -3.830, 0.0]}
  - {id: 72, position: [9.119, -1.136, 0.0]}
  - {id: 73, position: [8.856, 1.546, 0.0]}
  - {id: 74, position: [9.243, 4.141, 0.0]}
  - {id: 75, position: [9.136, 6.606, 0.0]}
  - {id: 76, position: [9.216, 8.982, 0.0]}
  - {id: 77, position: [9.386, 11.555, 0.0]}
  - {id: 78, position: [9.310, 14.491, 0.0]}
  - {id: 79, position: [9.182, 17.015, 0.0]}
  - {id: 80, position: [8.885, 19.324, 0.0]}
  - {id: 81, position: [6.378, -19.276, 0.0]}
  - {id: 82, position: [6.686, -16.996, 0.0]}
  - {id: 83, position: [6.620, -14.499, 0.0]}
  - {id: 84, position: [6.719, -11.744, 0.0]}
  - {id: 85, position: [6.705, -8.906, 0.0]}
  - {id: 86, position: [6.725, -6.636, 0.0]}
  - {id: 87, position: [6.206, -3.712, 0.0]}
  - {id: 88, position: [6.680, -1.585, 0.0]}
  - {id: 89, position: [6.403, 1.277, 0.0]}
  - {id: 90, position: [6.590, 3.759, 0.0]}
  - {id: 91, position: [6.470, 6.660, 0.0]}
  - {id: 92, position: [6.416, 8.910, 0.0]}
  - {id: 93, position: [6.217, 11.838, 0.0]}
  - {id: 94, position: [6.756, 14.145, 0.0]}
  - {id: 95, position: [6.624, 16.758, 0.0]}
  - {id: 96, position: [6.540, 19.395, 0.0]}
  - {id: 97, position: [4.126, -19.271, 0.0]}
  - {id: 98, position: [4.165, -16.966, 0.0]}
  - {id: 99, position: [4.148, -14.107, 0.0]}
  - {id: 100, position: [3.985, -11.508, 0.0]}
  - {id: 101, position: [4.173, -8.858, 0.0]}
  - {id: 102, position: [3.652, -6.520, 0.0]}
  - {id: 103, position: [4.016, -3.876, 0.0]}
  - {id: 104, position: [4.065, -1.378, 0.0]}
  - {id: 105, position: [3.639, 1.519, 0.0]}
  - {id: 106, position: [3.706, 3.843, 0.0]}
  - {id: 107, position: [4.153, 6.528, 0.0]}
  - {id: 108, position: [4.111, 9.036, 0.0]}
  - {id: 109, position: [4.182, 11.483, 0.0]}
  - {id: 110, position: [3.737, 14.041, 0.0]}
  - {id: 111, position: [3.898, 16.774, 0.0]}
  - {id: 112, position: [4.166, 19.426, 0.0]}
  - {id: 113, position: [1.071, -19.553, 0.0]}
  - {id: 114, position: [1.046, -17.047, 0.0]}
  - {id: 115, position: [1.067, -14.295, 0.0]}
  - {id: 116, position: [1.504, -11.528, 0.0]}
  - {id: 117, position: [1.448, -8.806, 0.0]}
  - {id: 118, position: [1.453, -6.770, 0.0]}
  - {id: 119, position: [1.588, -3.650, 0.0]}
  - {id: 120, position: [1.387, -1.584, 0.0]}
  - {id: 121, position: [1.419, 1.260, 0.0]}
  - {id: 122, position: [1.359, 4.066, 0.0]}
  - {id: 123, position: [1.516, 6.263, 0.0]}
  - {id: 124, position: [1.018, 8.859, 0.0]}
  - {id: 125, position: [1.071, 11.481, 0.0]}
  - {id: 126, position: [1.386, 14.388, 0.0]}
  - {id: 127, position: [1.531, 17.027, 0.0]}
  - {id: 128, position: [1.226, 19.613, 0.0]}
  - {id: 129, position: [-1.223, -19.466, 0.0]}
  - {id: 130, position: [-1.570, -17.132, 0.0]}
  - {id: 131, position: [-1.461, -14.406, 0.0]}
  - {id: 132, position: [-1.379, -11.900, 0.0]}
  - {id: 133, position: [-1.580, -9.201, 0.0]}
  - {id: 134, position: [-1.190, -6.465, 0.0]}
  - {id: 135, position: [-1.194, -3.792, 0.0]}
  - {id: 136, position: [-1.461, -1.408, 0.0]}
  - {id: 137, position: [-1.524, 1.282, 0.0]}
  - {id: 138, position: [-1.352, 4.035, 0.0]}
  - {id: 139, position: [-1.072, 6.747, 0.0]}
  - {id: 140, position: [-1.232, 8.941, 0.0]}
  - {id: 141, position: [-1.271, 11.818, 0.0]}
  - {id: 142, position: [-1.491, 14.267, 0.0]}
  - {id: 143, position: [-1.283, 16.759, 0.0]}
  - {id: 144, position: [-1.007, 19.331, 0.0]}
  - {id: 145, position: [-3.710, -19.738, 0.0]}
  - {id: 146, position: [-4.199, -16.637, 0.0]}
  - {id: 147, position: [-4.118, -14.337, 0.0]}
  - {id: 148, position: [-3.619, -11.842, 0.0]}
  - {id: 149, position: [-3.741, -8.960, 0.0]}
  - {id: 150, position: [-4.117, -6.399, 0.0]}
  - {id: 151, position: [-3.995, -4.054, 0.0]}
  - {id: 152, position: [-4.046, -1.572, 0.0]}
  - {id: 153, position: [-3.767, 1.022, 0.0]}
  - {id: 154, position: [-4.059, 4.085, 0.0]}
  - {id: 155, position: [-3.996, 6.683, 0.0]}
  - {id: 156, position: [-4.015, 9.201, 0.0]}
  - {id: 157, position: [-3.814, 11.885, 0.0]}
  - {id: 158, position: [-3.721, 14.573, 0.0]}
  - {id: 159, position: [-3.900, 16.745, 0.0]}
  - {id: 160, position: [-4.048, 19.698, 0.0]}
  - {id: 161, position: [-6.592, -19.454, 0.0]}
  - {id: 162, position: [-6.620, -16.781, 0.0]}
  - {id: 163, position: [-6.359, -14.125, 0.0]}
  - {id: 164, position: [-6.245, -11.413, 0.0]}
  - {id: 165, position: [-6.295, -8.843, 0.0]}
  - {id: 166, position: [-6.358, -6.214, 0.0]}
  - {id: 167, position: [-6.338, -3.883, 0.0]}
  - {id: 168, position: [-6.780, -1.390, 0.0]}
  - {id: 169, position: [-6.531, 1.559, 0.0]}
  - {id: 170, position: [-6.483, 4.161, 0.0]}
  - {id: 171, position: [-6.487, 6.774, 0.0]}
  - {id: 172, position: [-6.482, 9.184, 0.0]}
  - {id: 173, position: [-6.723, 11.743, 0.0]}
  - {id: 174, position: [-6.357, 14.557, 0.0]}
  - {id: 175, position: [-6.668, 16.866, 0.0]}
  - {id: 176, position: [-6.588, 19.755, 0.0]}
  - {id: 177, position: [-9.198, -19.588, 0.0]}
  - {id: 178, position: [-9.244, -16.618, 0.0]}
  - {id: 179, position: [-9.357, -14.407, 0.0]}
  - {id: 180, position: [-9.303, -11.673, 0.0]}
  - {id: 181, position: [-9.375, -9.129, 0.0]}
  - {id: 182, position: [-9.105, -6.755, 0.0]}
  - {id: 183, position: [-9.060, -3.699, 0.0]}
  - {id: 184, position: [-9.008, -1.438, 0.0]}
  - {id: 185, position: [-9.355, 1.249, 0.0]}
  - {id: 186, position: [-8.970, 3.968, 0.0]}
  - {id: 187, position: [-9.064, 6.311, 0.0]}
  - {id: 188, position: [-9.391, 9.295, 0.0]}
  - {id: 189, position: [-9.188, 11.950, 0.0]}
  - {id: 190, position: [-8.974, 14.372, 0.0]}
  - {id: 191, position: [-8.968, 17.149, 0.0]}
  - {id: 192, position: [-8.928, 19.424, 0.0]}
  - {id: 193, position: [-11.693, -19.487, 0.0]}
  - {id: 194, position: [-11.664, -16.687, 0.0]}
  - {id: 195, position: [-11.500, -14.194, 0.0]}
  - {id: 196, position: [-11.436, -11.552, 0.0]}
  - {id: 197, position: [-11.847, -9.343, 0.0]}
  - {id: 198, position: [-11.979, -6.276, 0.0]}
  - {id: 199, position: [-11.523, -3.980, 0.0]}
  - {id: 200, position: [-11.939, -1.597, 0.0]}
  - {id: 201, position: [-11.591, 1.440, 0.0]}
  - {id: 202, position: [-11.994, 3.772, 0.0]}
  - {id: 203, position: [-11.892, 6.242, 0.0]}
  - {id: 204, position: [-11.932, 8.826, 0.0]}
  - {id: 205, position: [-11.793, 11.550, 0.0]}
  - {id: 206, position: [-11.850, 14.189, 0.0]}
  - {id: 207, position: [-11.821, 17.105, 0.0]}
  - {id: 208, position: [-11.829, 19.464, 0.0]}
  - {id: 209, position: [-14.050, -19.753, 0.0]}
  - {id: 210, position: [-14.092, -16.826, 0.0]}
  - {id: 211, position: [-14.434, -14.589, 0.0]}
  - {id: 212, position: [-14.416, -11.402, 0.0]}
  - {id: 213, position: [-14.489, -9.147, 0.0]}
  - {id: 214, position: [-14.006, -6.731, 0.0]}
  - {id: 215, position: [-14.231, -3.746, 0.0]}
  - {id: 216, position: [-14.186, -1.067, 0.0]}
  - {id: 217, position: [-14.065, 1.139, 0.0]}
  - {id: 218, position: [-14.517, 4.042, 0.0]}
  - {id: 219, position: [-14.203, 6.451, 0.0]}
  - {id: 220, position: [-14.155, 9.027, 0.0]}
  - {id: 221, position: [-14.226, 11.420, 0.0]}
  - {id: 222, position: [-14.581, 14.580, 0.0]}
  - {id: 223, position: [-14.455, 16.848, 0.0]}
  - {id: 224, position: [-14.216, 19.738, 0.0]}
  - {id: 225, position: [-17.077, -19.456, 0.0]}
  - {id: 226, position: [-16.677, -16.673, 0.0]}
  - {id: 227, position: [-16.619, -14.282, 0.0]}
  - {id: 228, position: [-16.885, -11.586, 0.0]}
  - {id: 229, position: [-16.603, -8.978, 0.0]}
  - {id: 230, position: [-16.628, -6.262, 0.0]}
  - {id: 231, position: [-16.867, -4.031, 0.0]}
  - {id: 232, position: [-16.640, -1.510, 0.0]}
  - {id: 233, position: [-16.827, 1.025, 0.0]}
  - {id: 234, position: [-17.073, 3.617, 0.0]}
  - {id: 235, position: [-17.182, 6.270, 0.0]}
  - {id: 236, position: [-16.612, 9.188, 0.0]}
  - {id: 237, position: [-17.165, 11.453, 0.0]}
  - {id: 238, position: [-16.832, 14.558, 0.0]}
  - {id: 239, position: [-17.171, 17.086, 0.0]}
  - {id: 240, position: [-17.197, 19.225, 0.0]}
  - {id: 241, position: [-19.451, -19.745, 0.0]}
  - {id: 242, position: [-19.730, -17.044, 0.0]}
  - {id: 243, position: [-19.268, -14.261, 0.0]}
  - {id: 244, position: [-19.411, -11.758, 0.0]}
  - {id: 245, position: [-19.703, -8.841, 0.0]}
  - {id: 246, position: [-19.482, -6.577, 0.0]}
  - {id: 247, position: [-19.799, -3.678, 0.0]}
  - {id: 248, position: [-19.788, -1.387, 0.0]}
  - {id: 249, position: [-19.472, 1.374, 0.0]}
  - {id: 250, position: [-19.222, 4.033, 0.0]}
  - {id: 251, position: [-19.739, 6.348, 0.0]}
  - {id: 252, position: [-19.424, 8.864, 0.0]}
  - {id: 253, position: [-19.462, 11.576, 0.0]}
  - {id: 254, position: [-19.569, 14.595, 0.0]}
  - {id: 255, position: [-19.358, 16.749, 0.0]}
  - {id: 256, position: [-19.433, 19.498, 0.0]}

formation:
  name: grid_256
  leader: 1
  shape: grid
  spacing: 2.0
  density: sparse            # lattice neighbours + diagonal braces; other pairs only repel
  gains: {k: 1.4, b: 3.0}    # Table I; normalised per edge by degree (controller.gain_normalisation, docs/formation_stability.md)
  collision_avoidance_distance: 1.0

goal: {x: 25.51, y: -15.52}

obstacles: []

controller:
  altitude_setpoint_m: 1.0
  nested_saturation:
    gains: [3.0, 0.9, 0.75, 0.7]
    bounds: [0.8, 0.6, 0.3, 0.15]
    bounds_order: b1_innermost
  altitude: {kp: 2.0, kv: 2.8}
  yaw: {kp: 4.0, kv: 4.0}

agent:
  rate_hz: 100
  input_timeout_s: 0.5

run:
  duration_s: 7680
  settle_tolerance_m: 0.05
  settle_hold_s: 3.0
