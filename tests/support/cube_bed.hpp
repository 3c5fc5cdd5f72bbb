#pragma once
// The YADE peer scene (/work/shared/peers/yade_polyhedra.py) rebuilt for Talus: "perturbed unit cubes"
// (the 8 corners (+-0.5)^3 m, each coordinate perturbed by U(-0.1, 0.1) m, convex hull) with a random
// uniform orientation, on a lattice of spacing 1.45 m (centres ((i+.5)s, (j+.5)s, (k+.5)s + 0.01)),
// density 2600 kg/m^3, g = 9.81 m/s^2, in a walled box (floor and four side walls, open top). Orientation
// draws are repeated (<= 2000) until the block does not intersect an already placed lattice neighbour.
// Walls are fixed 1 m thick slabs (Talus worlds hold polyhedra only) instead of YADE's infinite planes.
// Random numbers come from Talus's Rng (mt19937_64), not numpy, so the individual blocks differ from
// YADE's; the statistics of the scene are the same.
#include <cmath>
#include <vector>

#include "contact/narrow_phase.hpp"
#include "contact/shape.hpp"
#include "core/rng.hpp"
#include "engine/world.hpp"

namespace talus::engine::scenes {

struct CubeScene {
  World world;
  int blocks = 0;  ///< free blocks (the walls are the first 5 bodies)
};

inline CubeScene cube_scene(int nx, int ny, int nz, std::uint64_t seed = 12345) {
  const double s = 1.45, Lx = nx * s, Ly = ny * s, height = nz * s + 2.0;
  CubeScene out{World(Vec3(0, 0, -9.81)), nx * ny * nz};
  auto wall = [&](const Vec3& lo, const Vec3& hi) {
    BodyDefinition w;
    w.shape = blocks::Polyhedron::box(lo, hi);
    w.fixed = true;
    w.density = 2600.0;
    out.world.add_body(w);
  };
  wall(Vec3(-1, -1, -1), Vec3(Lx + 1, Ly + 1, 0));      // floor
  wall(Vec3(-1, -1, 0), Vec3(0, Ly + 1, height));       // x = 0
  wall(Vec3(Lx, -1, 0), Vec3(Lx + 1, Ly + 1, height));  // x = Lx
  wall(Vec3(0, -1, 0), Vec3(Lx, 0, height));            // y = 0
  wall(Vec3(0, Ly, 0), Vec3(Lx, Ly + 1, height));       // y = Ly
  Rng rng(seed);
  contact::NarrowPhase np;
  std::vector<contact::ConvexPolyhedron> placed(static_cast<std::size_t>(nx * ny * nz));
  std::vector<char> has(placed.size(), 0);
  auto index = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::vector<Vec3> v;
        for (int c = 0; c < 8; ++c)
          v.emplace_back((c & 1 ? 0.5 : -0.5) + rng.uniform(-0.1, 0.1), (c & 2 ? 0.5 : -0.5) + rng.uniform(-0.1, 0.1),
                         (c & 4 ? 0.5 : -0.5) + rng.uniform(-0.1, 0.1));
        const blocks::Polyhedron local = blocks::Polyhedron::from_points(v, 1e-9);
        const Vec3 centre((i + 0.5) * s, (j + 0.5) * s, (k + 0.5) * s + 0.01);
        const Vec3 c0 = local.mass_properties().centroid;
        blocks::Polyhedron shape;
        contact::ConvexPolyhedron posed;
        for (int attempt = 0; attempt < 2000; ++attempt) {
          Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
          q.normalize();
          shape = local.transformed(q.toRotationMatrix(), centre - q.toRotationMatrix() * c0);
          posed = contact::ConvexPolyhedron::from_block(shape, centre);
          posed = posed.posed(contact::Pose{centre, Quat::Identity()});
          const blocks::Aabb b = shape.bounds();
          bool ok = b.min.x() > 0 && b.min.y() > 0 && b.min.z() > 0 && b.max.x() < Lx && b.max.y() < Ly;
          for (int dk = -1; dk <= 0 && ok; ++dk)
            for (int dj = -1; dj <= 1 && ok; ++dj)
              for (int di = -1; di <= 1 && ok; ++di) {
                const int ii = i + di, jj = j + dj, kk = k + dk;
                if (ii < 0 || jj < 0 || kk < 0 || ii >= nx || jj >= ny) continue;
                const std::size_t n = static_cast<std::size_t>(index(ii, jj, kk));
                if (!has[n]) continue;
                contact::Manifold m;
                if (np.detect(0, posed, 1, placed[n], m) && m.gap < 0) ok = false;
              }
          if (ok) break;
        }
        const std::size_t n = static_cast<std::size_t>(index(i, j, k));
        placed[n] = posed;
        has[n] = 1;
        BodyDefinition d;
        d.shape = shape;
        d.density = 2600.0;
        out.world.add_body(d);
      }
  return out;
}

}  // namespace talus::engine::scenes
