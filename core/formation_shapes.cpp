#include "core/formation_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/Dense>

#include "core/constants.hpp"
#include "core/slot_assignment.hpp"

namespace swarm {
namespace {


// Pairs within 1 % of a shell length belong to that shell. The coordinates are
// computed in floating point (errors ~1e-15 relative) and the closest two
// shells of any shape here differ by far more than 1 % (1 and sqrt(2) on the
// grid, 2 cos(pi/N) and 3 - O(1/N^2) on a ring).
constexpr double kShellTolerance = 1.01;

// Dense up to this many vehicles under Density::kAuto: 36 edges for 9
// vehicles; the 45 of 10 would already be mostly redundant.
constexpr std::size_t kAutoDenseMaxVehicles = 9;

// ---------------------------------------------------------------- shapes ---

std::vector<Vec2> line_points(std::size_t count, double spacing) {
  std::vector<Vec2> p;
  for (std::size_t k = 0; k < count; ++k) p.emplace_back(-static_cast<double>(k) * spacing, 0.0);
  return p;
}

// Row r of the triangle holds r + 1 lattice slots; a partial last row takes
// the middle slots so the shape stays symmetric about the leader's axis.
std::vector<Vec2> delta_points(std::size_t count, double spacing) {
  const double row_step = spacing * std::sqrt(3.0) / 2.0;
  std::vector<Vec2> p;
  for (std::size_t row = 0; p.size() < count; ++row) {
    const std::size_t slots = row + 1;
    const std::size_t take = std::min(slots, count - p.size());
    const std::size_t first = (slots - take) / 2;
    for (std::size_t k = first; k < first + take; ++k)
      p.emplace_back(-static_cast<double>(row) * row_step,
                     (static_cast<double>(k) - static_cast<double>(row) / 2.0) * spacing);
  }
  return p;
}

std::vector<Vec2> grid_points(std::size_t count, double spacing) {
  std::size_t columns = 1;
  while (columns * columns < count) ++columns;
  std::vector<Vec2> p;
  for (std::size_t row = 0; p.size() < count; ++row) {
    const std::size_t take = std::min(columns, count - p.size());
    const std::size_t first = (columns - take) / 2;  // centre a partial last row, on the lattice
    for (std::size_t c = first; c < first + take; ++c)
      p.emplace_back(-static_cast<double>(row) * spacing, static_cast<double>(c) * spacing);
  }
  return p;
}

std::vector<Vec2> ring_points(std::size_t count, double spacing) {
  const double n = static_cast<double>(count);
  const double radius = spacing / (2.0 * std::sin(kPi / n));  // side of the regular polygon = spacing
  std::vector<Vec2> p;
  for (std::size_t k = 0; k < count; ++k) {
    const double angle = 2.0 * kPi * static_cast<double>(k) / n;
    p.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
  }
  return p;
}

// A 90 degree opening keeps every cross-arm pair at >= sqrt(2) spacings, so
// the nearest neighbours are the ones along each arm.
std::vector<Vec2> wedge_points(std::size_t count, double spacing) {
  const double c = std::sqrt(0.5);
  const Vec2 left(-c, c);
  const Vec2 right(-c, -c);
  std::vector<Vec2> p{Vec2::Zero()};
  for (std::size_t k = 1; p.size() < count; ++k) {
    p.push_back(static_cast<double>(k) * spacing * left);
    if (p.size() < count) p.push_back(static_cast<double>(k) * spacing * right);
  }
  return p;
}

// Axial hexagon coordinates (q, r); ring k is walked corner to corner.
std::vector<Vec2> hexagon_points(std::size_t count, double spacing) {
  static const int kDirections[6][2] = {{1, 0}, {0, 1}, {-1, 1}, {-1, 0}, {0, -1}, {1, -1}};
  auto position = [spacing](int q, int r) {
    return Vec2(spacing * (q + r / 2.0), spacing * r * std::sqrt(3.0) / 2.0);
  };
  std::vector<Vec2> p{Vec2::Zero()};
  for (int ring = 1; p.size() < count; ++ring) {
    int q = kDirections[4][0] * ring;
    int r = kDirections[4][1] * ring;
    for (int side = 0; side < 6; ++side)
      for (int step = 0; step < ring; ++step) {
        if (p.size() < count) p.push_back(position(q, r));
        q += kDirections[side][0];
        r += kDirections[side][1];
      }
  }
  return p;
}

struct ShapeSpec {
  std::string name;
  std::size_t min_count;
  std::vector<Vec2> (*points)(std::size_t count, double spacing);
};

const std::vector<ShapeSpec>& shape_specs() {
  static const std::vector<ShapeSpec> specs{
      {"line", 2, line_points},   {"delta", 3, delta_points}, {"grid", 2, grid_points},
      {"ring", 3, ring_points},   {"wedge", 2, wedge_points}, {"hexagon", 2, hexagon_points},
  };
  return specs;
}

const ShapeSpec& find_shape(const std::string& name) {
  for (const auto& spec : shape_specs())
    if (spec.name == name) return spec;
  std::string known;
  for (const auto& n : shape_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown formation shape '" + name + "' (known shapes: " + known + ")");
}

// --------------------------------------------------- sparse edge choice ---

// Orthonormal basis of the rows added so far: the rank of the rigidity matrix
// grows one candidate row at a time without refactorising.
class RowSpace {
 public:
  // Adds `row` if it is independent of the rows so far; returns whether it was.
  bool add(Eigen::VectorXd row) {
    const double norm = row.norm();
    if (norm == 0.0) return false;
    for (int pass = 0; pass < 2; ++pass)  // twice: classical Gram-Schmidt loses orthogonality otherwise
      for (const auto& q : basis_) row -= q.dot(row) * q;
    // Rows are unit vectors; exact lattice dependencies leave ~1e-15.
    if (row.norm() <= 1e-9 * norm) return false;
    basis_.push_back(row / row.norm());
    return true;
  }
  std::size_t rank() const { return basis_.size(); }

 private:
  std::vector<Eigen::VectorXd> basis_;
};

Eigen::VectorXd rigidity_row(const std::vector<Vec2>& p, std::size_t i, std::size_t j) {
  Eigen::VectorXd row = Eigen::VectorXd::Zero(2 * static_cast<Eigen::Index>(p.size()));
  const Vec2 u = (p[i] - p[j]).normalized();
  row.segment<2>(2 * static_cast<Eigen::Index>(i)) = u;
  row.segment<2>(2 * static_cast<Eigen::Index>(j)) = -u;
  return row;
}

bool all_collinear(const std::vector<Vec2>& p) {
  if (p.size() < 3) return true;
  std::size_t far = 0;
  for (std::size_t k = 1; k < p.size(); ++k)
    if ((p[k] - p[0]).norm() > (p[far] - p[0]).norm()) far = k;
  const Vec2 axis = p[far] - p[0];
  const double length = axis.norm();
  for (const auto& q : p) {
    const Vec2 d = q - p[0];
    if (std::abs(axis.x() * d.y() - axis.y() * d.x()) > 1e-9 * length * length) return false;
  }
  return true;
}

// selected[i][j] (i < j): point pairs to constrain. See make_shape in the header.
std::vector<std::vector<bool>> sparse_pairs(const std::vector<Vec2>& p, double spacing) {
  const std::size_t n = p.size();
  std::vector<std::vector<bool>> selected(n, std::vector<bool>(n, false));
  struct Pair {
    std::size_t i, j;
    double length;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) pairs.push_back({i, j, (p[i] - p[j]).norm()});
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.length < b.length; });

  // A complete framework of non-collinear points is infinitesimally rigid
  // (rank 2N-3); collinear points only ever reach N-1.
  const std::size_t target_rank = n < 2 ? 0 : (all_collinear(p) ? n - 1 : 2 * n - 3);
  RowSpace rows;
  std::vector<std::size_t> degree(n, 0);
  auto take = [&](const Pair& pair) {
    selected[pair.i][pair.j] = true;
    ++degree[pair.i];
    ++degree[pair.j];
    rows.add(rigidity_row(p, pair.i, pair.j));
  };

  std::size_t next = 0;
  while (next < pairs.size() && pairs[next].length <= kShellTolerance * spacing) take(pairs[next++]);
  // The next shell braces the lattice: it makes grid cells rigid and, being
  // redundant on the triangular lattice and the ring, removes fold-over
  // ambiguities that a minimally rigid set would leave.
  if (next < pairs.size()) {
    const double brace = kShellTolerance * pairs[next].length;
    while (next < pairs.size() && pairs[next].length <= brace) take(pairs[next++]);
  }

  // Still flexible (the wedge's straight arms, partial lattice rows): add the
  // rank-raising pair whose busier endpoint is least connected, shortest
  // first, so no vehicle becomes a hub. A row that is dependent now stays
  // dependent as rows are added, so such pairs are dropped for good.
  std::vector<Pair> candidates(pairs.begin() + static_cast<std::ptrdiff_t>(next), pairs.end());
  while (rows.rank() < target_rank && !candidates.empty()) {
    std::stable_sort(candidates.begin(), candidates.end(), [&degree](const Pair& a, const Pair& b) {
      const std::size_t da = std::max(degree[a.i], degree[a.j]);
      const std::size_t db = std::max(degree[b.i], degree[b.j]);
      return da != db ? da < db : a.length < b.length;
    });
    std::vector<Pair> kept;
    bool added = false;
    for (const auto& c : candidates) {
      if (added) {
        kept.push_back(c);
        continue;
      }
      if (rows.add(rigidity_row(p, c.i, c.j))) {
        selected[c.i][c.j] = true;
        ++degree[c.i];
        ++degree[c.j];
        added = true;
      }
    }
    candidates.swap(kept);
  }
  return selected;
}

}  // namespace

// ------------------------------------------------------------ public API ---

const std::vector<std::string>& shape_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& spec : shape_specs()) n.push_back(spec.name);
    return n;
  }();
  return names;
}

std::vector<Vec2> shape_points(const std::string& name, std::size_t count, double spacing) {
  const ShapeSpec& spec = find_shape(name);
  if (count < spec.min_count)
    throw std::invalid_argument("formation shape '" + name + "' needs at least " + std::to_string(spec.min_count) +
                                " vehicles (got " + std::to_string(count) + ")");
  if (!(std::isfinite(spacing) && spacing > 0)) {
    std::ostringstream got;
    got << std::setprecision(3) << spacing;
    throw std::invalid_argument("formation shape '" + name + "' needs a spacing > 0 m (got " + got.str() + ")");
  }
  std::vector<Vec2> points = spec.points(count, spacing);
  const Vec2 leader = points.front();
  for (auto& p : points) p -= leader;
  return points;
}

Formation make_shape(const std::string& name, const std::vector<VehicleId>& members, VehicleId leader,
                     const ShapeOptions& options) {
  const std::vector<Vec2> points = shape_points(name, members.size(), options.spacing);
  const std::size_t n = members.size();

  // Point of each member: the leader's is 0, the others follow in order.
  const auto leader_it = std::find(members.begin(), members.end(), leader);
  const std::size_t leader_index = leader_it == members.end() ? 0 : static_cast<std::size_t>(leader_it - members.begin());
  std::vector<std::size_t> point_of(n);
  for (std::size_t m = 0, next = 1; m < n; ++m) point_of[m] = (m == leader_index) ? 0 : next++;

  const bool dense = options.density == ShapeOptions::Density::kDense ||
                     (options.density == ShapeOptions::Density::kAuto && n <= kAutoDenseMaxVehicles);
  std::vector<std::vector<bool>> selected;
  if (!dense) {
    selected = sparse_pairs(points, options.spacing);
    // Every member also keeps its distance to the leader: eq. (21) gives the
    // goal term only to vehicles with a desired distance to the leader
    // (L_igd = L_i1d), and the swarm's centre moves at a rate proportional
    // to the number of vehicles that feel the goal over N (internal pair forces
    // cancel in the sum). With lattice edges alone an 18-vehicle wedge took
    // ~300 s per e-fold to close its last metre; with the leader's star it
    // settles like the dense shape. Not for the line: its star lies along one
    // axis and takes the stiffness past the critical value of
    // docs/formation_stability.md (1.11 of it at 100 vehicles).
    if (name != "line")
      for (std::size_t j = 1; j < n; ++j) selected[0][j] = true;
  }

  Formation f;
  f.name = name;
  f.members = members;
  f.leader = leader;
  for (std::size_t m = 0; m < n; ++m) f.layout.push_back(points[point_of[m]]);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const std::size_t pa = std::min(point_of[a], point_of[b]);
      const std::size_t pb = std::max(point_of[a], point_of[b]);
      if (dense || selected[pa][pb]) f.edges.push_back({members[a], members[b], (points[pa] - points[pb]).norm()});
    }
  return f;
}

Formation assign_to_positions(const Formation& formation, const std::vector<std::pair<VehicleId, Vec2>>& positions) {
  const std::size_t n = formation.members.size();
  if (formation.layout.size() != n || n < 2) return formation;
  const auto leader_it = std::find(formation.members.begin(), formation.members.end(), formation.leader);
  if (leader_it == formation.members.end()) return formation;
  const std::size_t leader = static_cast<std::size_t>(leader_it - formation.members.begin());

  // Points with the leader's first, as assign_shape_points wants them;
  // holder[j] is the member that holds point j now.
  std::vector<std::size_t> holder{leader};
  for (std::size_t m = 0; m < n; ++m)
    if (m != leader) holder.push_back(m);
  std::vector<Vec2> points, where(n);
  for (std::size_t m : holder) points.push_back(formation.layout[m]);
  for (std::size_t m = 0; m < n; ++m) {
    const auto it = std::find_if(positions.begin(), positions.end(),
                                 [&](const auto& p) { return p.first == formation.members[m]; });
    if (it == positions.end()) return formation;
    where[m] = it->second;
  }
  const SlotAssignment assignment = assign_shape_points(points, where, leader);

  // Member m takes the point member holder[point_of[m]] held; an edge between
  // the old holders of two points joins their new holders.
  std::vector<std::size_t> new_holder_of_old(n);
  Formation next = formation;
  for (std::size_t m = 0; m < n; ++m) {
    new_holder_of_old[holder[assignment.point_of[m]]] = m;
    next.layout[m] = points[assignment.point_of[m]];
  }
  std::map<VehicleId, std::size_t> index;
  for (std::size_t m = 0; m < n; ++m) index[formation.members[m]] = m;
  for (auto& e : next.edges) {
    const auto i = index.find(e.id_i), j = index.find(e.id_j);
    if (i == index.end() || j == index.end()) return formation;  // an edge to a non-member: leave it as given
    VehicleId a = formation.members[new_holder_of_old[i->second]];
    VehicleId b = formation.members[new_holder_of_old[j->second]];
    if (index[a] > index[b]) std::swap(a, b);  // keep id_i before id_j in member order
    e.id_i = a;
    e.id_j = b;
  }
  return next;
}

}  // namespace swarm
