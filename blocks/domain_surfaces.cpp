#include "blocks/domain_surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/orientation.hpp"

namespace talus::blocks {

namespace {

constexpr const char* kNames[kDomainSurfaceCount] = {
    "base", "top", "west", "east", "south", "north", "slope_face", "upper_face", "toe", "excavation", "surface"};

}  // namespace

const char* surface_name(DomainSurface s) { return kNames[static_cast<int>(s)]; }

std::optional<DomainSurface> parse_surface(const std::string& name) {
  for (int k = 0; k < kDomainSurfaceCount; ++k)
    if (name == kNames[k]) return static_cast<DomainSurface>(k);
  return std::nullopt;
}

DomainSurfaces::DomainSurfaces(const DomainSettings& d, double tolerance) : offset_tolerance_(100.0 * tolerance) {
  Vec3 lo = d.min, hi = d.max;
  if (d.type == "prism") {
    lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (const Vec3& p : d.section) {
      lo = lo.cwiseMin(p).cwiseMin(p + d.extrusion);
      hi = hi.cwiseMax(p).cwiseMax(p + d.extrusion);
    }
  }
  int k = 0;
  const auto add = [&](const Vec3& n, const Vec3& point, DomainSurface s) {
    planes_[static_cast<std::size_t>(k++)] = Named{Plane{n, n.dot(point)}, s};
  };
  // The slope's own planes first: a horizontal upper face at z = max is the upper face, not the top.
  if (d.type == "slope") {
    add(normal_from_dip(d.face_dip, d.face_dip_direction), d.face_point, DomainSurface::SlopeFace);
    add(normal_from_dip(d.upper_dip, d.upper_dip_direction), d.upper_point, DomainSurface::UpperFace);
    if (std::isfinite(d.toe_elevation)) add(Vec3::UnitZ(), Vec3(0, 0, d.toe_elevation), DomainSurface::Toe);
  }
  add(-Vec3::UnitZ(), lo, DomainSurface::Base);
  add(Vec3::UnitZ(), hi, DomainSurface::Top);
  add(-Vec3::UnitX(), lo, DomainSurface::West);
  add(Vec3::UnitX(), hi, DomainSurface::East);
  add(-Vec3::UnitY(), lo, DomainSurface::South);
  add(Vec3::UnitY(), hi, DomainSurface::North);
}

std::optional<DomainSurface> DomainSurfaces::of(const Face& f) const {
  if (f.origin == FaceOrigin::Excavation) return DomainSurface::Excavation;
  if (f.origin != FaceOrigin::Domain) return std::nullopt;
  for (const std::optional<Named>& p : planes_) {
    if (!p) break;
    if (f.plane.normal.dot(p->plane.normal) > 1.0 - 5e-13 &&
        std::abs(f.plane.offset - p->plane.offset) <= offset_tolerance_)
      return p->surface;
  }
  // A face of a prism's section that lies on no face of its bounding box.
  return f.plane.normal.z() < -0.5 ? DomainSurface::Base : DomainSurface::Surface;
}

}  // namespace talus::blocks
