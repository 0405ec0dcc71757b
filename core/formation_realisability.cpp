#include "core/formation_realisability.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace swarm {
namespace {

struct Constraint {
  Eigen::Index a, b;
  double distance;
};

using Layout = Eigen::MatrixX2d;  // one row per vehicle, m

std::string number(double value, int precision = 3) {
  std::ostringstream s;
  s << std::setprecision(precision) << value;
  return s.str();
}

// Two values printed with just enough digits to tell them apart.
std::pair<std::string, std::string> distinguishable(double a, double b) {
  for (int precision = 3; precision < 12; ++precision) {
    auto sa = number(a, precision), sb = number(b, precision);
    if (sa != sb) return {sa, sb};
  }
  return {number(a, 12), number(b, 12)};
}

double rms_residual(const Layout& x, const std::vector<Constraint>& constraints) {
  if (constraints.empty()) return 0.0;
  double sum = 0;
  for (const auto& c : constraints) {
    const double error = (x.row(c.a) - x.row(c.b)).norm() - c.distance;
    sum += error * error;
  }
  return std::sqrt(sum / static_cast<double>(constraints.size()));
}

// Classical MDS: G = -1/2 J D J (D squared distances, J = I - 11^T/n); the
// layout is the two leading eigenvectors scaled by sqrt(eigenvalue).
// `eigenvalues` returns the spectrum in descending order.
Layout classical_mds(const Eigen::MatrixXd& distances, Eigen::VectorXd* eigenvalues) {
  const Eigen::Index n = distances.rows();
  const Eigen::MatrixXd squared = distances.array().square().matrix();
  const Eigen::MatrixXd centring =
      Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  const Eigen::MatrixXd gram = -0.5 * centring * squared * centring;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  Layout x = Layout::Zero(n, 2);
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(2, n); ++k) {
    const Eigen::Index column = n - 1 - k;  // eigenvalues come in ascending order
    x.col(k) = eigen.eigenvectors().col(column) * std::sqrt(std::max(0.0, eigen.eigenvalues()(column)));
  }
  if (eigenvalues) *eigenvalues = eigen.eigenvalues().reverse();
  return x;
}

// Moore-Penrose inverse of the constraint graph's Laplacian (the V of SMACOF).
Eigen::MatrixXd laplacian_pseudo_inverse(Eigen::Index n, const std::vector<Constraint>& constraints) {
  Eigen::MatrixXd laplacian = Eigen::MatrixXd::Zero(n, n);
  for (const auto& c : constraints) {
    laplacian(c.a, c.a) += 1;
    laplacian(c.b, c.b) += 1;
    laplacian(c.a, c.b) -= 1;
    laplacian(c.b, c.a) -= 1;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(laplacian);
  const double largest = eigen.eigenvalues().maxCoeff();
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < n; ++k)
    if (eigen.eigenvalues()(k) > 1e-9 * largest) inverse(k) = 1.0 / eigen.eigenvalues()(k);
  return eigen.eigenvectors() * inverse.asDiagonal() * eigen.eigenvectors().transpose();
}

// SMACOF (stress majorisation, unit weights on the constrained pairs): every
// Guttman transform x <- V^+ B(x) x lowers the stress, so it is a safe
// global phase; it converges only linearly, hence the polish below.
void smacof(Layout& x, const std::vector<Constraint>& constraints, const Eigen::MatrixXd& v_plus) {
  double stress = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 1000; ++iteration) {
    Layout bx = Layout::Zero(x.rows(), 2);
    double next_stress = 0;
    for (const auto& c : constraints) {
      const Eigen::RowVector2d d = x.row(c.a) - x.row(c.b);
      const double length = d.norm();
      next_stress += (length - c.distance) * (length - c.distance);
      if (length < 1e-12) continue;  // coincident: the majoriser's term is zero there
      bx.row(c.a) += c.distance / length * d;
      bx.row(c.b) -= c.distance / length * d;
    }
    if (next_stress < 1e-24 || (std::isfinite(stress) && stress - next_stress <= 1e-10 * stress)) break;
    stress = next_stress;
    x = v_plus * bx;
  }
}

// Levenberg-Marquardt on the distance errors |x_a - x_b| - L_ab: quadratic
// convergence near a layout that meets the distances.
void polish(Layout& x, const std::vector<Constraint>& constraints) {
  const Eigen::Index n = x.rows();
  auto cost_of = [&constraints](const Layout& layout) {
    double sum = 0;
    for (const auto& c : constraints) {
      const double e = (layout.row(c.a) - layout.row(c.b)).norm() - c.distance;
      sum += e * e;
    }
    return sum;
  };
  double cost = cost_of(x);
  double damping = 1e-3;
  for (int iteration = 0; iteration < 200 && cost > 1e-26; ++iteration) {
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    Eigen::VectorXd gradient = Eigen::VectorXd::Zero(2 * n);
    for (const auto& c : constraints) {
      const Eigen::Vector2d d = (x.row(c.a) - x.row(c.b)).transpose();
      const double length = d.norm();
      if (length < 1e-12) continue;
      const Eigen::Vector2d u = d / length;
      const double error = length - c.distance;
      const Eigen::Matrix2d uu = u * u.transpose();
      normal.block<2, 2>(2 * c.a, 2 * c.a) += uu;
      normal.block<2, 2>(2 * c.b, 2 * c.b) += uu;
      normal.block<2, 2>(2 * c.a, 2 * c.b) -= uu;
      normal.block<2, 2>(2 * c.b, 2 * c.a) -= uu;
      gradient.segment<2>(2 * c.a) += error * u;
      gradient.segment<2>(2 * c.b) -= error * u;
    }
    bool improved = false;
    while (!improved && damping < 1e12) {
      // Marquardt scaling plus a floor: the normal matrix is singular along
      // the rigid motions and for vehicles without constraints.
      Eigen::MatrixXd damped = normal;
      for (Eigen::Index k = 0; k < 2 * n; ++k) damped(k, k) += damping * (normal(k, k) + 1e-9);
      const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
      Layout trial = x;
      for (Eigen::Index k = 0; k < n; ++k) trial.row(k) += step.segment<2>(2 * k).transpose();
      const double trial_cost = cost_of(trial);
      if (std::isfinite(trial_cost) && trial_cost < cost) {
        const bool stalled = cost - trial_cost <= 1e-15 * cost;
        x = trial;
        cost = trial_cost;
        damping = std::max(damping / 3.0, 1e-12);
        improved = true;
        if (stalled) return;
      } else {
        damping *= 4.0;
      }
    }
    if (!improved) return;
  }
}

// All-pairs shortest paths over the constrained pairs, with the next hop for
// reconstructing a path.
struct ShortestPaths {
  Eigen::MatrixXd length;
  std::vector<std::vector<Eigen::Index>> next;
};

ShortestPaths shortest_paths(Eigen::Index n, const std::vector<Constraint>& constraints) {
  const double infinity = std::numeric_limits<double>::infinity();
  ShortestPaths sp{Eigen::MatrixXd::Constant(n, n, infinity),
                   std::vector<std::vector<Eigen::Index>>(static_cast<std::size_t>(n),
                                                          std::vector<Eigen::Index>(static_cast<std::size_t>(n), -1))};
  for (Eigen::Index k = 0; k < n; ++k) {
    sp.length(k, k) = 0;
    sp.next[static_cast<std::size_t>(k)][static_cast<std::size_t>(k)] = k;
  }
  for (const auto& c : constraints) {
    sp.length(c.a, c.b) = sp.length(c.b, c.a) = c.distance;
    sp.next[static_cast<std::size_t>(c.a)][static_cast<std::size_t>(c.b)] = c.b;
    sp.next[static_cast<std::size_t>(c.b)][static_cast<std::size_t>(c.a)] = c.a;
  }
  for (Eigen::Index k = 0; k < n; ++k)
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        if (sp.length(i, k) + sp.length(k, j) < sp.length(i, j)) {
          sp.length(i, j) = sp.length(i, k) + sp.length(k, j);
          sp.next[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
              sp.next[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
        }
  return sp;
}

// --------------------------------------- planar realisability, by step ---

std::string pair_name(VehicleId a, VehicleId b) { return std::to_string(a) + "-" + std::to_string(b); }

// The formation's distances as constraints between vertex indices: members
// first, then any vehicle only an edge names.
struct DistanceSet {
  std::vector<VehicleId> ids;           // vertex index -> vehicle id
  std::vector<Constraint> constraints;  // one per constrained pair
  std::string problem;                  // a malformed distance (then the rest is partial)
  double longest = 0;                   // m
  bool dense = false;                   // every pair constrained
};

DistanceSet collect_distances(const Formation& formation, double tolerance) {
  DistanceSet set;
  std::map<VehicleId, Eigen::Index> index;
  auto vertex = [&](VehicleId id) {
    const auto [it, inserted] = index.emplace(id, static_cast<Eigen::Index>(set.ids.size()));
    if (inserted) set.ids.push_back(id);
    return it->second;
  };
  for (VehicleId id : formation.members) vertex(id);

  std::map<std::pair<Eigen::Index, Eigen::Index>, double> by_pair;
  for (const auto& e : formation.edges) {
    const std::string name = "distance " + pair_name(e.id_i, e.id_j);
    if (e.id_i == e.id_j) {
      set.problem = name + " pairs a vehicle with itself";
      return set;
    }
    if (!std::isfinite(e.distance) || e.distance < 0) {
      set.problem = name + " = " + number(e.distance) + " m is not a distance";
      return set;
    }
    const Eigen::Index i = vertex(e.id_i), j = vertex(e.id_j);
    const std::pair<Eigen::Index, Eigen::Index> key{std::min(i, j), std::max(i, j)};
    const auto [it, inserted] = by_pair.emplace(key, e.distance);
    if (!inserted && std::abs(it->second - e.distance) > tolerance) {
      const auto [first, second] = distinguishable(it->second, e.distance);
      set.problem = name + " is given twice, as " + first + " m and " + second + " m";
      return set;
    }
  }
  for (const auto& [key, distance] : by_pair) set.constraints.push_back({key.first, key.second, distance});
  for (const auto& c : set.constraints) set.longest = std::max(set.longest, c.distance);
  const auto n = static_cast<std::size_t>(set.ids.size());
  set.dense = set.constraints.size() == n * (n - 1) / 2;
  return set;
}

// Start 1: classical MDS on the distances, completed by shortest paths when
// sparse (exact for a dense set that is realisable); pairs in different
// components get a length that keeps the components apart. Starts 2..:
// seeded uniform layouts over the set's extent, for the local minima of the
// stress that a single start can fall into. `gram_eigenvalues`: of start 1.
std::vector<Layout> starting_layouts(const DistanceSet& set, const ShortestPaths& paths,
                                     Eigen::VectorXd& gram_eigenvalues) {
  const Eigen::Index n = static_cast<Eigen::Index>(set.ids.size());
  Eigen::MatrixXd completed = paths.length;
  double finite = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::isfinite(completed(i, j))) finite = std::max(finite, completed(i, j));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (!std::isfinite(completed(i, j))) completed(i, j) = finite + set.longest;
  if (set.dense)
    for (const auto& c : set.constraints) completed(c.a, c.b) = completed(c.b, c.a) = c.distance;
  std::vector<Layout> starts{classical_mds(completed, &gram_eigenvalues)};
  const double extent = completed.maxCoeff();
  for (unsigned seed = 1; seed <= 8; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uniform(-extent / 2, extent / 2);
    Layout x(n, 2);
    for (Eigen::Index k = 0; k < n; ++k) x.row(k) << uniform(rng), uniform(rng);
    starts.push_back(x);
  }
  return starts;
}

// SMACOF then Levenberg-Marquardt from each start; the layout of least RMS
// residual (stops early at one exact to rounding error).
Layout best_layout(std::vector<Layout> starts, const DistanceSet& set, double& residual) {
  const Eigen::Index n = static_cast<Eigen::Index>(set.ids.size());
  const Eigen::MatrixXd v_plus = laplacian_pseudo_inverse(n, set.constraints);
  // Below this the layout meets the distances to rounding error: no better start exists.
  const double exact = 1e-9 * std::max(1.0, set.longest);
  // A residual that is never finite (distances so far apart that the stress
  // overflows, found by fuzz/fuzz_samples) must still leave a layout to name
  // the failing distance from.
  Layout best = starts.front();
  residual = std::numeric_limits<double>::infinity();
  for (auto& x : starts) {
    smacof(x, set.constraints, v_plus);
    polish(x, set.constraints);
    const double r = rms_residual(x, set.constraints);
    if (r < residual) {
      residual = r;
      best = x;
    }
    if (residual <= exact) break;
  }
  return best;
}

// A distance longer than a path through other constrained pairs cannot be
// met in any dimension: the worst such excess, named with its path and what
// the best layout gives (empty when there is none).
std::string explain_path_violation(const DistanceSet& set, const ShortestPaths& paths, const Layout& best,
                                   const std::string& rms) {
  const auto& ids = set.ids;
  const Constraint* worst_path = nullptr;
  double worst_excess = 1e-9 * std::max(1.0, set.longest);
  for (const auto& c : set.constraints) {
    const double excess = c.distance - paths.length(c.a, c.b);
    if (excess > worst_excess) {
      worst_excess = excess;
      worst_path = &c;
    }
  }
  if (!worst_path) return {};
  const Constraint& c = *worst_path;
  std::vector<Eigen::Index> path{c.a};
  while (path.back() != c.b) path.push_back(paths.next[static_cast<std::size_t>(path.back())][static_cast<std::size_t>(c.b)]);
  const double achieved = (best.row(c.a) - best.row(c.b)).norm();
  const auto [wanted, layout] = distinguishable(c.distance, achieved);
  std::ostringstream s;
  s << "distance " << pair_name(ids[c.a], ids[c.b]) << " = " << wanted << " m cannot be met: ";
  if (path.size() == 3) {
    const Eigen::Index m = path[1];
    s << "distances " << pair_name(ids[c.a], ids[m]) << ", " << pair_name(ids[m], ids[c.b]) << " and "
      << pair_name(ids[c.a], ids[c.b]) << " (" << number(paths.length(c.a, m)) << ", " << number(paths.length(m, c.b))
      << ", " << wanted << " m) violate the triangle inequality: " << pair_name(ids[c.a], ids[m]) << " + "
      << pair_name(ids[m], ids[c.b]) << " = " << number(paths.length(c.a, c.b)) << " m";
  } else {
    s << "it is longer than the path ";
    for (std::size_t k = 0; k < path.size(); ++k) s << (k ? "-" : "") << ids[static_cast<std::size_t>(path[k])];
    s << " = " << number(paths.length(c.a, c.b)) << " m";
  }
  s << "; best planar layout gives " << layout << " m (" << rms << ")";
  return s.str();
}

// The distance the best layout misses most; for a dense set, also whether the
// distances fit no point set at all or need more than two dimensions (from
// the Gram matrix eigenvalues).
std::string explain_worst_distance(const DistanceSet& set, const Layout& best, const Eigen::VectorXd& gram_eigenvalues,
                                   double tolerance, const std::string& rms) {
  const auto& ids = set.ids;
  const Constraint* worst = &set.constraints.front();
  double worst_error = -1;
  for (const auto& c : set.constraints) {
    const double error = std::abs((best.row(c.a) - best.row(c.b)).norm() - c.distance);
    if (error > worst_error) {
      worst_error = error;
      worst = &c;
    }
  }
  const auto [wanted, layout] = distinguishable(worst->distance, (best.row(worst->a) - best.row(worst->b)).norm());
  std::ostringstream s;
  s << "distance " << pair_name(ids[worst->a], ids[worst->b]) << " = " << wanted
    << " m cannot be met: best planar layout gives " << layout << " m (" << rms << ")";
  if (set.dense) {
    // Distance errors up to `tolerance` move a Gram eigenvalue by at most
    // about n * longest * tolerance (m^2): below that an eigenvalue counts as 0.
    const double zero = static_cast<double>(ids.size()) * set.longest * std::max(tolerance, 1e-12);
    const Eigen::Index dimensions = (gram_eigenvalues.array() > zero).count();
    const double lowest = gram_eigenvalues.minCoeff();
    if (lowest < -zero)
      s << "; the distances fit no point set in any dimension (Gram matrix eigenvalue " << number(lowest) << " m^2)";
    else if (dimensions > 2)
      s << "; the distances need " << dimensions << " dimensions (third Gram matrix eigenvalue "
        << number(gram_eigenvalues(2)) << " m^2)";
  }
  return s.str();
}

}  // namespace

RealisabilityReport check_planar_realisability(const Formation& formation, double tolerance) {
  RealisabilityReport report;
  const DistanceSet set = collect_distances(formation, tolerance);
  if (!set.problem.empty()) {
    report.problem = set.problem;
    return report;
  }
  if (set.constraints.empty()) {
    report.realisable = true;
    return report;
  }
  const ShortestPaths paths = shortest_paths(static_cast<Eigen::Index>(set.ids.size()), set.constraints);
  Eigen::VectorXd gram_eigenvalues;
  const Layout best = best_layout(starting_layouts(set, paths, gram_eigenvalues), set, report.residual);
  report.realisable = report.residual <= tolerance;
  if (report.realisable) return report;

  const std::string rms = "RMS error " + number(report.residual) + " m over the " +
                          std::to_string(set.constraints.size()) + " distances > tolerance " + number(tolerance) + " m";
  report.problem = explain_path_violation(set, paths, best, rms);
  if (report.problem.empty()) report.problem = explain_worst_distance(set, best, gram_eigenvalues, tolerance, rms);
  return report;
}

}  // namespace swarm
