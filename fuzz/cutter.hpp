#pragma once
/// Fuzz target: blocks::cut of a box by random persistent planes and discs. The cutter must throw
/// InputError or return blocks that each pass validate(model tolerance) and whose volumes add up to the
/// box volume (a box is convex and has no excavation, so cutting only partitions it; sliver handling
/// "uncut" skips a cut and "report" keeps the sliver, neither removes volume) within the bound that the
/// faces' flatness allows (volume_slack below) plus 1e-12 of the box for rounding.
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <string>

#include "blocks/cutter.hpp"
#include "core/error.hpp"
#include "fuzz_input.hpp"

namespace talus::fuzz {

/// Largest volume error [m^3] that the faces of `b` allow: sum over its faces of d_f A_f, d_f the largest
/// distance of a vertex of face f from its plane and A_f its area. A vertex within the model tolerance
/// of a cutting plane is on it and keeps its coordinates (docs/blocks.md), so a face may be off its plane
/// by up to the tolerance, and two blocks that share a face may fan it from different vertices. Each fan
/// lies within d_f of the plane, so it encloses the planar face's volume to within d_f A_f; summed over
/// the blocks, the internal faces' two fans and the box faces bound the difference to the box volume.
inline double volume_slack(const blocks::Polyhedron& b) {
  double slack = 0.0;
  for (int f = 0; f < int(b.faces().size()); ++f) {
    const blocks::Face& face = b.faces()[static_cast<std::size_t>(f)];
    double off = 0.0;
    for (int v : face.loop)
      off = std::max(off, std::abs(face.plane.signed_distance(b.vertices()[static_cast<std::size_t>(v)])));
    slack += off * b.face_area(f);
  }
  return slack;
}

/// One input of the target; a broken invariant goes through fail().
inline int run_cutter(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  blocks::ModelSettings s;
  // Box: mostly a sane size from the input, one time in eight hostile corners (must be refused).
  if (in.integer(0, 7) == 0) {
    s.domain.min = in.vec3();
    s.domain.max = in.vec3();
  } else {
    s.domain.min = Vec3::Zero();
    s.domain.max = Vec3::Constant(0.5) + 20.0 * in.vec3_of([&] { return in.unit(); });
  }
  s.cut.sliver_action = (in.byte() & 1) ? blocks::SliverAction::Report : blocks::SliverAction::Uncut;
  const int n = in.integer(0, 10);
  const Vec3 extent = s.domain.max - s.domain.min;
  for (int i = 0; i < n; ++i) {
    blocks::FractureSettings f;
    // Centre on a 1/16 grid of the box: planes through corners, edges and earlier intersection lines.
    f.center = s.domain.min + in.vec3_of([&] { return in.integer(0, 16) / 16.0; }).cwiseProduct(extent);
    // Dip on a 15-degree grid half the time (faces parallel to box faces and to each other), else any.
    f.dip = in.integer(0, 1) ? 15.0 * in.integer(0, 6) : 90.0 * in.unit();
    f.dip_direction = in.integer(0, 1) ? 15.0 * in.integer(0, 23) : 360.0 * in.unit() * 0.999999;
    f.radius = in.integer(0, 2) == 0 ? 0.05 + in.unit() * extent.norm() : std::numeric_limits<double>::infinity();
    s.fractures.push_back(f);
  }
  blocks::Model m;
  try {
    m = blocks::cut(s, 1);
  } catch (const InputError&) {
    return 0;
  } catch (const std::exception& e) {
    fail("cut threw a non-InputError exception:", e.what());
  }
  const double box = extent.x() * extent.y() * extent.z();
  if (!(std::isfinite(box) && box > 0.0)) fail("cut accepted a degenerate box");
  double sum = 0.0, slack = 0.0;
  for (std::size_t i = 0; i < m.blocks.size(); ++i) {
    const std::string why = m.blocks[i].validate(m.tolerance);
    if (!why.empty()) fail("invalid block", std::to_string(i) + ": " + why);
    sum += m.blocks[i].volume();
    slack += volume_slack(m.blocks[i]);
  }
  if (!(std::abs(sum - box) <= 1e-12 * box + slack)) {
    char why[200];
    std::snprintf(why, sizeof why, "%.17g vs %.17g (relative %.3g, %zu blocks, flatness bound %.3g relative)", sum, box,
                  (sum - box) / box, m.blocks.size(), slack / box);
    fail("volume not conserved", why);
  }
  return 0;
}

}  // namespace talus::fuzz
