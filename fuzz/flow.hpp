#pragma once
/// Fuzz target: the flow network builder and solver on hostile fracture sets. 0-12 fractures in a box
/// (discs, convex polygons, persistent planes; centres and normals on coarse grids half the time, so
/// fractures touch, share planes, end on each other's rims and lie in the box faces), random network
/// settings and boundary faces, mesh or graph. Invariants: only InputError (bad settings) or
/// NumericalError (a singular system, named) escapes; every trace lies in both fractures' planes and in
/// the box (within 100 tolerances); a solution has finite heads inside the range of the boundary heads
/// for the graph (positive weights: discrete maximum principle), and a mass balance error above 1e-7
/// only with a warning saying so.
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/orientation.hpp"
#include "flow/flow.hpp"
#include "fuzz_input.hpp"

namespace talus::fuzz {

inline blocks::Fracture fuzz_fracture(Input& in, const Vec3& size, int id) {
  blocks::Fracture f;
  const bool grid = in.integer(0, 1);
  const Vec3 c = grid ? Vec3(in.vec3_of([&] { return in.integer(0, 8) / 8.0; })).cwiseProduct(size)
                      : Vec3(in.vec3_of([&] { return 1.2 * in.unit() - 0.1; })).cwiseProduct(size);
  Vec3 n = grid ? normal_from_dip(15.0 * in.integer(0, 6), 15.0 * in.integer(0, 23))
                : normal_from_dip(90.0 * in.unit(), 359.99 * in.unit());
  if (n.z() < 0) n = -n;
  f.plane = {n, n.dot(c)};
  f.center = c;
  f.id = id;
  f.aperture = in.integer(0, 3) == 0 ? 1e-6 + 1e-3 * in.unit() : 1e-4;
  const int shape = in.integer(0, 3);
  if (shape == 0) {
    f.shape = blocks::FractureShape::Persistent;
  } else if (shape == 1) {  // a convex polygon: a rectangle in the plane
    const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    const double a = 0.05 + in.unit() * size.norm(), b = 0.05 + in.unit() * size.norm();
    f.polygon = {c - a * u - b * v, c + a * u - b * v, c + a * u + b * v, c - a * u + b * v};
    f.shape = blocks::FractureShape::Polygon;
    f.radius = std::hypot(a, b);
  } else {
    f.shape = blocks::FractureShape::Disc;
    f.radius = 0.02 + in.unit() * size.norm() * 0.7;
  }
  return f;
}

inline void check_traces(const flow::Network& net) {
  const double slack = 100 * net.tolerance + 1e-12;
  for (const flow::Trace& t : net.traces) {
    for (const Vec3& p : {t.p, t.q}) {
      if (!p.allFinite()) fail("trace end not finite");
      if (((p - net.lo).array() < -slack).any() || ((p - net.hi).array() > slack).any())
        fail("trace end outside the box");
      for (int f : {t.a, t.b}) {
        if (f < 0) continue;
        const flow::NetworkFracture& fr = net.fractures[std::size_t(f)];
        const double d = std::abs(fr.normal.dot(p - fr.origin));
        if (d > slack) fail("trace end off its fracture's plane by", std::to_string(d));
      }
    }
  }
}

inline int run_flow(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  const Vec3 box = Vec3::Constant(1.0) + 9.0 * in.vec3_of([&] { return in.unit(); });
  std::vector<blocks::Fracture> fr;
  const int n = in.integer(0, 12);
  for (int i = 0; i < n; ++i) fr.push_back(fuzz_fracture(in, box, i));
  flow::FlowSettings s;
  s.discretisation = in.integer(0, 1) ? "mesh" : "graph";
  s.solver = "cholmod";
  s.element_size = box.norm() / (4.0 + 12.0 * in.unit());
  s.network.remove_dead_ends = in.integer(0, 1);
  s.network.disc_sides = in.integer(3, 24);
  const int axis = in.integer(0, 2);
  s.tensor = in.integer(0, 3) == 0;
  const double h_hi = 10.0 * in.unit(), h_lo = -10.0 * in.unit();
  s.boundary = {{flow::BoxFace(2 * axis), h_hi, std::nullopt}, {flow::BoxFace(2 * axis + 1), h_lo, std::nullopt}};
  try {
    const flow::Network net = flow::build_network(fr, Vec3::Zero(), box, s.network, flow::condition_faces(s));
    check_traces(net);
    const flow::FlowRun r = flow::run_flow(fr, Vec3::Zero(), box, s, 1);
    if (!r.faces) fail("no face solution");
    for (double h : r.faces->head)
      if (!std::isfinite(h)) fail("head not finite");
    if (r.disc.method == flow::Method::Graph)
      for (double h : r.faces->head)
        if (h > h_hi + 1e-9 * (1 + std::abs(h_hi)) || h < std::min(h_lo, 0.0) - 1e-9 * (1 + std::abs(h_lo)))
          fail("graph head outside the boundary heads", std::to_string(h));
    // Balance errors above 1e-7 (apertures differing by 1e3 and more: docs/flow.md, "Stability") must be
    // reported; above 1e-3 run_flow throws.
    if (r.faces->inflow > 0 && r.faces->balance_error > 1e-7) {
      bool warned = false;
      for (const std::string& w : r.warnings) warned |= w.find("mass balance") != std::string::npos;
      if (!warned) fail("mass balance error without a warning", std::to_string(r.faces->balance_error));
    }
    if (r.tensor && !r.tensor->permeability.allFinite()) fail("tensor not finite");
  } catch (const InputError&) {
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    if (what.find("singular") == std::string::npos && what.find("CHOLMOD") == std::string::npos &&
        what.find("mass balance") == std::string::npos)
      fail("unexpected numerical error", what);
  }
  return 0;
}

}  // namespace talus::fuzz
