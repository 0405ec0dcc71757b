#!/usr/bin/env python3
"""Writes deploy/scenarios/grid_{10,30,100}.yaml: the scale scenarios of the
benchmarks. Deterministic (fixed seed), so re-running reproduces the files.
With --counts and --directory, other sizes elsewhere (e.g. the 250 and 1000
vehicles of bench/inprocess_scale, beyond what DDS carries: not shipped).

usage: bench/make_grid_scenarios.py [--counts 10,30,100] [--directory deploy/scenarios]

Initial positions: vehicle k sits near grid point k-1 of the formation (the
same square lattice core/formation_shapes.cpp builds, leader at the corner,
rows trailing along -x, columns along +y), but on a looser lattice
(kStartSpacing) with a uniform jitter, so every pair starts >= kMinStart apart
(nothing collides or even repels at start: the avoidance distance is 1 m) and
the formation has to contract and translate to reach the goal."""
import argparse
import math
import os
import random
import sys

kSpacing = 2.0        # m, desired nearest-neighbour distance (formation.spacing)
kStartSpacing = 2.6   # m, lattice of the initial positions
kJitter = 0.3         # m, uniform in [-kJitter, kJitter] on x and y
kMinStart = 1.5       # m, required minimum initial separation (checked)
kGoalOffset = (6.0, 4.0)  # m, goal relative to the leader's start
kSeed = 20240613
# K_ij of eq. (17): Table I's K. The controller normalises it per edge by the
# degrees of the edge's two vehicles (controller.gain_normalisation: degree,
# docs/formation_stability.md), so no hand scaling is needed for the grid.
kPairGain = 1.4
# Settle times in-process grow with N (only the leader and its neighbours feel
# the goal, every vehicle adds drag): run.duration_s leaves ~1.5x margin.
kDuration = {10: 200, 30: 600, 100: 3000}
kDurationPerVehicle = 30  # s per vehicle for the other sizes (the same ~1.5x margin as grid_100)


def grid_points(count, spacing):
    columns = 1
    while columns * columns < count:
        columns += 1
    points = []
    row = 0
    while len(points) < count:
        take = min(columns, count - len(points))
        first = (columns - take) // 2
        for c in range(first, first + take):
            points.append((-row * spacing, c * spacing))
        row += 1
    return points


def write(count, directory):
    rng = random.Random(kSeed + count)
    lattice = grid_points(count, kStartSpacing)
    columns = math.ceil(math.sqrt(count))
    # Centre the start lattice on the origin.
    cx = -(math.ceil(count / columns) - 1) * kStartSpacing / 2
    cy = (columns - 1) * kStartSpacing / 2
    start = [(x - cx + rng.uniform(-kJitter, kJitter), y - cy + rng.uniform(-kJitter, kJitter)) for x, y in lattice]
    closest = min(math.dist(a, b) for i, a in enumerate(start) for b in start[i + 1:])
    assert closest >= kMinStart, closest
    goal = (round(start[0][0] + kGoalOffset[0], 2), round(start[0][1] + kGoalOffset[1], 2))
    half = max(30, math.ceil(columns * kStartSpacing + 20))
    lines = [
        f"# Scale benchmark: {count} vehicles fly a sparse {columns}-column grid of",
        f"# spacing {kSpacing} m to a goal {kGoalOffset[0]:g} m ahead and {kGoalOffset[1]:g} m left of the leader's start.",
        f"# Written by bench/make_grid_scenarios.py (seed {kSeed + count}): starts on a",
        f"# {kStartSpacing} m lattice with +-{kJitter} m jitter, closest pair {closest:.2f} m apart.",
        f"name: grid_{count}",
        f'description: "{count} vehicles, sparse grid of spacing {kSpacing} m, goal ({goal[0]:g}, {goal[1]:g})"',
        "",
        "world:",
        f"  limits: {{x: [-{half}, {half}], y: [-{half}, {half}], z: [0, 20]}}",
        "  physics_rate_hz: 1000",
        "  state_rate_hz: 100",
        "  command_timeout_s: 0.5",
        "  collision_distance_m: 0.3",
        "",
        "vehicle: {mass_kg: 1.0, gravity_mps2: 9.81}",
        "",
        "vehicles:",
    ]
    for k, (x, y) in enumerate(start, start=1):
        lines.append(f"  - {{id: {k}, position: [{x:.3f}, {y:.3f}, 0.0]}}")
    lines += [
        "",
        "formation:",
        f"  name: grid_{count}",
        "  leader: 1",
        f"  shape: grid",
        f"  spacing: {kSpacing}",
        "  density: sparse            # lattice neighbours + diagonal braces; other pairs only repel",
        f"  gains: {{k: {kPairGain}, b: 3.0}}    # Table I; normalised per edge by degree (controller.gain_normalisation, docs/formation_stability.md)",
        "  collision_avoidance_distance: 1.0",
        "",
        f"goal: {{x: {goal[0]:g}, y: {goal[1]:g}}}",
        "",
        "obstacles: []",
        "",
        "controller:",
        "  altitude_setpoint_m: 1.0",
        "  nested_saturation:",
        "    gains: [3.0, 0.9, 0.75, 0.7]",
        "    bounds: [0.8, 0.6, 0.3, 0.15]",
        "    bounds_order: b1_innermost",
        "  altitude: {kp: 2.0, kv: 2.8}",
        "  yaw: {kp: 4.0, kv: 4.0}",
        "",
        "agent:",
        "  rate_hz: 100",
        "  input_timeout_s: 0.5",
        "",
        "run:",
        f"  duration_s: {kDuration.get(count, kDurationPerVehicle * count)}",
        "  settle_tolerance_m: 0.05",
        "  settle_hold_s: 3.0",
        "",
    ]
    path = os.path.join(directory, f"grid_{count}.yaml")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print(f"{path}: closest start pair {closest:.2f} m, goal {goal}")


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", default="10,30,100", help="vehicle counts, comma-separated (default: 10,30,100)")
    parser.add_argument("--directory", default=os.path.join(root, "deploy", "scenarios"),
                        help="where to write grid_<count>.yaml (default: deploy/scenarios)")
    args = parser.parse_args()
    try:
        counts = [int(c) for c in args.counts.split(",")]
    except ValueError:
        parser.error(f"--counts: '{args.counts}' is not a comma-separated list of integers")
    if any(c < 2 for c in counts):
        parser.error("--counts: every count must be >= 2")
    os.makedirs(args.directory, exist_ok=True)
    for n in counts:
        write(n, args.directory)


if __name__ == "__main__":
    main()
