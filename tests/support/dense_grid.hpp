#pragma once
// Dense assembly for the contact tests and benchmarks: a cubic grid of unit blocks touching face to face, each
// slightly enlarged (overlap 5e-4 m), rotated by up to 1e-3 rad and shifted by up to 1e-4 m (a cut block
// model after a little settling).
#include <cmath>
#include <vector>

#include "contact/shape.hpp"
#include "core/rng.hpp"

namespace talus::contact::scenes {

struct Assembly {
  std::vector<ConvexPolyhedron> local;  ///< body-local shapes
  std::vector<Pose> poses;
};

inline Assembly dense_grid(int side) {
  Assembly a;
  Rng rng(42);
  const double h = 0.5 * 1.0005;
  const ConvexPolyhedron cube =
      ConvexPolyhedron::from_block(blocks::Polyhedron::box(Vec3::Constant(-h), Vec3::Constant(h)), Vec3::Zero());
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) {
        Pose p;
        p.position = Vec3(i, j, k) + 1e-4 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        p.orientation = Quat(Eigen::AngleAxisd(1e-3 * rng.uniform(), rng.unit_vector()));
        a.local.push_back(cube);
        a.poses.push_back(p);
      }
  return a;
}

}  // namespace talus::contact::scenes
