#include "core/formation_bending.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <tuple>

#include "core/formation.hpp"

namespace swarm {

namespace {

// The rows behind the straight triples found from the edges, and from each
// row the triples (v_{i - 2^s}, v_i, v_{i + 2^s}) at every scale s (v sorted
// along the row). Two straight triples that share two vehicles lie on one
// line, so such triples are joined into a row; the triples' ratios give every
// vehicle of the row its coordinate along it, so the new triples' L_jk and
// lambda follow from the chain itself, with no edge between their ends.
// Without them a sparse line (edges to the first and second neighbours only)
// has only the short triples (v_{i-1}, v_i, v_{i+1}): straightening then
// spreads neighbour by neighbour and the slowest mode falls as 1/N^4.
void add_row_triples(std::vector<BendingTriple>& triples) {
  const std::size_t n = triples.size();
  std::vector<std::size_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = i;
  std::function<std::size_t(std::size_t)> root = [&](std::size_t i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
  std::map<std::pair<VehicleId, VehicleId>, std::size_t> by_pair;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = triples[i];
    for (const auto& key : {std::minmax(t.j, t.m), std::minmax(t.m, t.k), std::minmax(t.j, t.k)}) {
      const auto [it, fresh] = by_pair.emplace(key, i);
      if (!fresh) parent[root(i)] = root(it->second);
    }
  }
  std::map<std::size_t, std::vector<std::size_t>> rows;
  for (std::size_t i = 0; i < n; ++i) rows[root(i)].push_back(i);
  std::set<std::tuple<VehicleId, VehicleId, VehicleId>> known;
  for (const auto& t : triples) known.emplace(t.j, t.m, t.k);
  for (const auto& [r, members] : rows) {
    // Coordinates along the row: the first triple fixes the frame, each
    // triple with two placed vehicles places its third.
    std::map<VehicleId, double> x;
    const auto& first = triples[members.front()];
    x[first.j] = 0.0;
    x[first.k] = first.length;
    x[first.m] = first.lambda * first.length;
    for (bool grew = true; grew;) {
      grew = false;
      for (std::size_t i : members) {
        const auto& t = triples[i];
        const bool hj = x.count(t.j), hm = x.count(t.m), hk = x.count(t.k);
        if (hj + hm + hk != 2) continue;
        if (!hm) x[t.m] = x[t.j] + t.lambda * (x[t.k] - x[t.j]);
        else if (!hk) x[t.k] = x[t.j] + (x[t.m] - x[t.j]) / t.lambda;
        else x[t.j] = (x[t.m] - t.lambda * x[t.k]) / (1.0 - t.lambda);
        grew = true;
      }
    }
    std::vector<std::pair<double, VehicleId>> along;
    for (const auto& [id, c] : x) along.emplace_back(c, id);
    std::sort(along.begin(), along.end());
    for (std::size_t i = 0; i < along.size(); ++i)
      for (std::size_t span = 1; i >= span && i + span < along.size(); span *= 2) {
        VehicleId j = along[i - span].second, k = along[i + span].second;
        const VehicleId m = along[i].second;
        const double length = along[i + span].first - along[i - span].first;
        double lambda = (along[i].first - along[i - span].first) / length;
        if (j > k) {
          std::swap(j, k);
          lambda = 1.0 - lambda;
        }
        if (known.emplace(j, m, k).second) triples.push_back({j, k, m, lambda, length, 0.0});
      }
  }
}

}  // namespace

std::vector<BendingTriple> straight_triples(const Formation& f, const BendingParams& params) {
  std::vector<BendingTriple> out;
  if (!params.enabled) return out;
  std::map<std::pair<VehicleId, VehicleId>, double> length;
  std::map<VehicleId, std::vector<VehicleId>> neighbours;
  for (const auto& e : f.edges) {
    if (e.id_i == e.id_j) continue;
    length[std::minmax(e.id_i, e.id_j)] = e.distance;
    neighbours[e.id_i].push_back(e.id_j);
    neighbours[e.id_j].push_back(e.id_i);
  }
  auto edge = [&length](VehicleId a, VehicleId b) -> const double* {
    const auto it = length.find(std::minmax(a, b));
    return it == length.end() ? nullptr : &it->second;
  };
  // Every triangle of the edge graph once (v < a < b), kept when degenerate.
  for (auto& [v, list] : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  for (const auto& [v, list] : neighbours) {
    for (std::size_t x = 0; x < list.size(); ++x) {
      const VehicleId a = list[x];
      if (a <= v) continue;
      for (std::size_t y = x + 1; y < list.size(); ++y) {
        const VehicleId b = list[y];
        const double* ab = edge(a, b);
        if (!ab) continue;
        const double va = *edge(v, a), vb = *edge(v, b);
        // The vertex opposite the longest side is the one in between.
        VehicleId m = v, j = a, k = b;
        double jk = *ab;
        if (va >= vb && va >= *ab) { m = b; j = v; k = a; jk = va; }
        else if (vb >= va && vb >= *ab) { m = a; j = v; k = b; jk = vb; }
        if (!(*edge(j, m) + *edge(m, k) - jk <= params.collinear_tolerance * jk)) continue;
        if (j > k) std::swap(j, k);
        out.push_back({j, k, m, *edge(j, m) / jk, jk, 0.0});
      }
    }
  }
  add_row_triples(out);
  std::map<VehicleId, std::size_t> count;
  for (const auto& t : out) {
    ++count[t.j];
    ++count[t.k];
    ++count[t.m];
  }
  for (auto& t : out)
    t.k_gain = params.gain * 3.0 / static_cast<double>(count[t.j] + count[t.k] + count[t.m]);
  return out;
}

std::vector<BendingTriple> straight_triples_of(const Formation& f, VehicleId self, const BendingParams& params) {
  std::vector<BendingTriple> out;
  for (const auto& t : straight_triples(f, params))
    if (t.j == self || t.k == self || t.m == self) out.push_back(t);
  return out;
}

double bending_weight(double current_length, double desired_length, double trust) {
  return std::clamp(1.0 - std::abs(current_length - desired_length) / (trust * desired_length), 0.0, 1.0);
}

Vec2 bending_offset(const Vec2& xi_m, const Vec2& xi_j, const Vec2& xi_k, double lambda) {
  const Vec2 row = xi_k - xi_j;
  const double length = row.norm();
  if (length < kCoincidentDistance) return Vec2::Zero();
  const Vec2 u = row / length;
  const Vec2 e = xi_m - (1.0 - lambda) * xi_j - lambda * xi_k;  // offset from m's place on j-k
  return e - e.dot(u) * u;                                       // its part across the row
}

Vec2 bending_force(VehicleId self, const BendingTriple& t, const Vec2& xi_m, const Vec2& xi_j, const Vec2& xi_k,
                   double s, double trust) {
  const Vec2 across = bending_offset(xi_m, xi_j, xi_k, t.lambda);
  const double size = across.norm();
  if (size < kCoincidentDistance) return Vec2::Zero();
  const double w = bending_weight((xi_k - xi_j).norm(), t.length, trust);
  const Vec2 g = w * t.k_gain * s * std::tanh(size / s) * across / size;  // eq. (19)'s bounded profile
  if (self == t.m) return -g;
  if (self == t.j) return (1.0 - t.lambda) * g;
  if (self == t.k) return t.lambda * g;
  return Vec2::Zero();
}

}  // namespace swarm
