#pragma once
/// Cosine and sine of the small angles of one explicit step.
#include <cmath>

namespace talus {

/// c = cos t, s = sin t. Below 1e-3 rad (a step turns a contact or a block by far less) by Taylor
/// polynomials, exact to double precision there (first omitted terms t^6/720 and t^7/5040, < 1.4e-21
/// relative) and several times cheaper than std::cos and std::sin; above, by those.
inline void small_angle_cos_sin(double t, double& c, double& s) {
  if (std::abs(t) < 1e-3) {
    const double t2 = t * t;
    c = 1.0 - t2 * (0.5 - t2 * (1.0 / 24.0));
    s = t * (1.0 - t2 * (1.0 / 6.0 - t2 * (1.0 / 120.0)));
  } else {
    c = std::cos(t);
    s = std::sin(t);
  }
}

}  // namespace talus
