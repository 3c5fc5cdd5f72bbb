#pragma once
// Shared by the key-block tests: joint planes from dip and dip direction, and the tolerance of their closed forms.
#include <cmath>

#include "core/orientation.hpp"
#include "keyblock/block_theory.hpp"

namespace talus::keyblock::testing {

/// The library and the closed forms are both exact expressions in double precision (~1e-15 relative); 1e-9
/// leaves room for the half-space clipping (vertices within 1e-9 of the problem size).
constexpr double kRel = 1e-9;
inline double d2r(double d) { return d * kPi / 180.0; }

inline JointPlane plane(double dip, double dd, double phi, double c = 0.0) {
  JointPlane p;
  p.normal = normal_from_dip(dip, dd);
  p.friction_angle = phi;
  p.cohesion = c;
  return p;
}

}  // namespace talus::keyblock::testing
