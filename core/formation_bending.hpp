#pragma once
// The bending term (docs/safety.md, "Straight rows"): first-order stiffness
// across a straight row of vehicles, which the distance terms of eq. (16)
// cannot give.
//
// A triple of members m, j, k whose three desired distances are degenerate,
// L_jm + L_mk = L_jk (m lies on the segment j-k in the shape), is a straight
// row. Moving m by e across the row changes its distances to j and k only by
// O(e^2), so eq. (17) has no curvature there and such errors decay
// algebraically, not exponentially. For such a triple, with lambda = L_jm / L_jk,
//
//     e   = xi_m - (1 - lambda) xi_j - lambda xi_k      (m's offset from its place on j-k)
//     e_t = e - (e . u) u,  u = (xi_k - xi_j) / |xi_k - xi_j|   (the part across the row)
//     V_t = K_t b^2 ln cosh(|e_t| / b)                   (eq. 17's profile, in e_t)
//
// and, with u held fixed, -grad V_t gives the forces
//
//     g = K_t b tanh(|e_t| / b) e_t / |e_t|,   f_m = -g,  f_j = (1 - lambda) g,  f_k = lambda g,
//
// with b = BendingParams::saturation_m (0.5 m, not eq. 17's 3 m: linear for
// the residual offsets the term is for, a small push while a formation is
// still forming), times a weight w (bending_weight) that fades the term out
// while the row's ends are far from their distance. The three forces sum to
// zero, each is bounded by K_t b, and all are zero on the exact shape. Each
// agent computes only its own share, from the formation's edges and the two
// other vehicles' positions, which it already has. The three shares agree
// because every agent finds the same triples in the same formation.
//
// The leader takes no share (its f_j or f_k is dropped). Its goal term of
// eq. (20) is the only force that moves a straight row sideways as a whole;
// with the reaction it would drag the whole row (a mode of stiffness ~K/N,
// minutes for a 25-vehicle line). Without it the leader goes to the goal as
// before and the others straighten behind it. The stiffness matrix then is
// no longer symmetric: formation_stability's max_pole_real_part checks it.
//
// K_t = K_bend * 3 / (n_m + n_j + n_k), n_v = number of straight triples with
// vehicle v: like the degree normalisation of the pair gains (item 2,
// docs/formation_stability.md) it keeps each vehicle's summed bending
// stiffness below a bound independent of the formation's size.
#include <vector>

#include "core/potential_field.hpp"

namespace swarm {

struct Formation;
using VehicleId = std::uint32_t;

struct BendingParams {
  bool enabled = true;
  // K_bend (1): the summed bending gain a vehicle is normalised to. 2: a
  // 25-vehicle line's slowest bending mode e-folds in ~40 s (dense) and the
  // library stays linearly stable (test_formation_bending).
  double gain = 2.0;
  // s of V_t = K_t s^2 ln cosh(|e_t| / s), m: the force is linear (K_t e_t)
  // for offsets well below s and saturates at K_t s. Smaller than eq. (17)'s
  // b = 3 m, so that while a formation is still forming (rows not yet rows,
  // offsets of metres) the term stays a small push beside the distance terms.
  double saturation_m = 0.5;
  // bending_weight's trust: the term fades out as |d_jk - L_jk| grows to this fraction of L_jk.
  double trust = 0.25;
  // A triple counts as straight when L_jm + L_mk - L_jk <= tolerance * L_jk.
  // 1e-4 leaves out a regular polygon's corners up to 222 sides.
  double collinear_tolerance = 1e-4;
};

// One straight triple as one of its vehicles sees it: the other two by id.
struct BendingTriple {
  VehicleId j = 0;        // one end of the row
  VehicleId k = 0;        // the other end
  VehicleId m = 0;        // the vehicle in between (may be self, j or k are then the ends)
  double lambda = 0.0;    // L_jm / L_jk
  double length = 0.0;    // L_jk, m
  double k_gain = 0.0;    // K_t
};

// Every straight triple of the formation (each once, j < k).
std::vector<BendingTriple> straight_triples(const Formation& formation, const BendingParams& params);

// The straight triples that contain `self`.
std::vector<BendingTriple> straight_triples_of(const Formation& formation, VehicleId self, const BendingParams& params);

// How far the row is formed: w = clamp(1 - |d_jk - L_jk| / (trust L_jk), 0, 1),
// d_jk = |xi_k - xi_j| now. The force is scaled by w. A row whose ends are
// not yet at their distance (still forming, folded back on itself) has no
// direction worth straightening along; near the shape w = 1 to first order,
// so the linearisation at the shape (and its stability) is unchanged.
double bending_weight(double current_length, double desired_length, double trust);

// m's offset across the row, e_t above.
Vec2 bending_offset(const Vec2& xi_m, const Vec2& xi_j, const Vec2& xi_k, double lambda);

// self's share of the bending force of one triple (self is one of m, j, k),
// w g as above; s the saturation (BendingParams::saturation_m), trust as in
// bending_weight. Zero when j and k coincide.
Vec2 bending_force(VehicleId self, const BendingTriple& triple, const Vec2& xi_m, const Vec2& xi_j, const Vec2& xi_k,
                   double s, double trust = 0.25);

}  // namespace swarm
