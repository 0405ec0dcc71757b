// Placeholder until the shape library lands (being written now); see formation_shapes.hpp.
#include "core/formation_shapes.hpp"

#include <stdexcept>

namespace swarm {
const std::vector<std::string>& shape_names() { static const std::vector<std::string> n; return n; }
std::vector<Vec2> shape_points(const std::string& name, std::size_t, double) { throw std::invalid_argument("unknown shape '" + name + "'"); }
Formation make_shape(const std::string& name, const std::vector<VehicleId>&, VehicleId, const ShapeOptions&) { throw std::invalid_argument("unknown shape '" + name + "'"); }
RealisabilityReport check_planar_realisability(const Formation&, double) { return {}; }
}  // namespace swarm
