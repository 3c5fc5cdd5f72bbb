#pragma once
// Scenes of the flow benchmarks and studies (docs/performance/flow.md).
#include <vector>

#include "blocks/cutter.hpp"
#include "core/orientation.hpp"
#include "flow/flow.hpp"

namespace talus::flow::bench {

/// A 100 m cube with a Poisson DFN of power-law discs (r in [2, 30] m, exponent 2.6, isotropic):
/// p32 = 1.0 gives 10,119 discs with seed 7; p32 = 0.3 gives 2,404.
inline std::vector<blocks::Fracture> dfn(double p32, std::uint64_t seed = 7) {
  blocks::ModelSettings m;
  m.domain.min = Vec3::Zero();
  m.domain.max = Vec3::Constant(100.0);
  blocks::DfnSettings d;
  d.p32 = p32;
  d.radius_min = 2.0;
  d.radius_max = 30.0;
  d.exponent = 2.6;
  m.dfn.push_back(d);
  return blocks::generate_fractures(m, seed);
}

inline FlowSettings x_gradient(const std::string& method, double h = 0.0) {
  FlowSettings s;
  s.discretisation = method;
  s.element_size = h;
  s.boundary = {{BoxFace::XMin, 1.0, std::nullopt}, {BoxFace::XMax, 0.0, std::nullopt}};
  return s;
}

/// Nine fractures in a 10 m cube crossing at angles between 25 and 90 degrees (the convergence network):
/// three persistent planes and six discs.
inline std::vector<blocks::Fracture> angled_network() {
  std::vector<blocks::Fracture> fr;
  auto add = [&](const Vec3& c, double r, double dip, double dd, double b) {
    blocks::Fracture f;
    const Vec3 n = normal_from_dip(dip, dd);
    f.plane = {n, n.dot(c)};
    f.center = c;
    f.radius = r;
    f.shape = std::isinf(r) ? blocks::FractureShape::Persistent : blocks::FractureShape::Disc;
    f.aperture = b;
    f.id = FractureId(fr.size());
    fr.push_back(f);
  };
  const double inf = std::numeric_limits<double>::infinity();
  add({5, 5, 5}, inf, 65, 90, 1e-4);  // strikes N-S, dips east
  add({5, 5, 5}, inf, 80, 20, 8e-5);
  add({5, 5, 3}, inf, 25, 200, 1.2e-4);
  add({2.5, 3, 6}, 3.0, 55, 130, 1.5e-4);
  add({7, 6, 4}, 3.5, 40, 300, 9e-5);
  add({4, 7.5, 7}, 2.5, 85, 250, 1.1e-4);
  add({6.5, 2.5, 2.5}, 2.8, 35, 60, 1.3e-4);
  add({3, 5, 2}, 2.2, 70, 340, 7e-5);
  add({8, 8, 7.5}, 2.6, 50, 170, 1e-4);
  return fr;
}

}  // namespace talus::flow::bench
