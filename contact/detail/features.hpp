#pragma once
/// Internal to contact/: what the narrow-phase files share (contact/narrow_phase.cpp, common_plane.cpp,
/// manifold_builder.cpp, sphere_rows.cpp). Not part of the library's interface.
#include <Eigen/Core>
#include <limits>

#include "contact/manifold.hpp"

namespace talus::contact::detail {

using Vec2 = Eigen::Vector2d;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
/// Gaps up to this fraction of the pair's size above interaction_range still count as contact (rounding of
/// exactly touching bodies) [-].
inline constexpr double kTouchTolerance = 1e-12;

inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// A feature of a polyhedron: vertex, edge or face, by index.
struct Feature {
  FeatureKind kind = FeatureKind::None;
  int index = -1;
};

}  // namespace talus::contact::detail
