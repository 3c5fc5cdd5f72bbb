#include "keyblock/geometry.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace talus::keyblock {

namespace {

/// Minimum-norm point of the segment [a, b].
Vec3 min_norm_segment(const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  if (dd <= 0) return a;
  const double t = std::clamp(-a.dot(d) / dd, 0.0, 1.0);
  return a + t * d;
}

/// Minimum-norm point of the triangle (a, b, c) if it lies strictly inside it (else nullopt: the
/// minimum is then on an edge, which the segment candidates cover).
std::optional<Vec3> min_norm_triangle_interior(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const double a11 = e1.dot(e1), a12 = e1.dot(e2), a22 = e2.dot(e2);
  const double det = a11 * a22 - a12 * a12;
  if (det <= 1e-24 * a11 * a22) return std::nullopt;
  const double r1 = -a.dot(e1), r2 = -a.dot(e2);
  const double s = (r1 * a22 - r2 * a12) / det, t = (a11 * r2 - a12 * r1) / det;
  if (s < 0 || t < 0 || s + t > 1) return std::nullopt;
  return Vec3(a + s * e1 + t * e2);
}

}  // namespace

std::optional<Vec3> interior_direction(std::span<const Vec3> u_in, double* margin) {
  if (margin) *margin = 0.0;
  std::vector<Vec3> u;
  for (const Vec3& v : u_in)
    if (v.norm() > 0) u.push_back(v.normalized());
  if (u.empty()) {  // no constraint: the whole space
    if (margin) *margin = 1.0;
    return Vec3::UnitZ();
  }
  const std::size_t n = u.size();
  Vec3 best = u[0];
  auto consider = [&](const Vec3& p) {
    if (p.squaredNorm() < best.squaredNorm()) best = p;
  };
  for (std::size_t i = 0; i < n; ++i) {
    consider(u[i]);
    for (std::size_t j = i + 1; j < n; ++j) {
      consider(min_norm_segment(u[i], u[j]));
      for (std::size_t k = j + 1; k < n; ++k)
        if (auto p = min_norm_triangle_interior(u[i], u[j], u[k])) consider(*p);
    }
  }
  const double m = best.norm();
  if (m <= kConeTolerance) return std::nullopt;
  // Optimality (Kolmogorov): p is the min-norm point of the hull iff u_k . p >= |p|^2 for every k.
  // If it fails, the origin is inside the hull of four or more points and the cone has no interior.
  for (const Vec3& v : u)
    if (v.dot(best) < m * m - 1e-12) return std::nullopt;
  if (margin) *margin = m;
  return Vec3(best / m);
}

bool cone_is_nonzero(std::span<const Vec3> u_in) {
  std::vector<Vec3> u;
  for (const Vec3& v : u_in)
    if (v.norm() > 0) u.push_back(v.normalized());
  bool independent_pair = false;
  for (std::size_t i = 0; i < u.size(); ++i)
    for (std::size_t j = i + 1; j < u.size(); ++j) {
      const Vec3 e = u[i].cross(u[j]);
      if (e.norm() <= kConeTolerance) continue;
      independent_pair = true;
      for (const Vec3& cand : {Vec3(e.normalized()), Vec3(-e.normalized())}) {
        bool inside = true;
        for (const Vec3& v : u)
          if (v.dot(cand) < -kConeTolerance) {
            inside = false;
            break;
          }
        if (inside) return true;
      }
    }
  if (!independent_pair) {
    // All constraints parallel: a half-space, a plane (u and -u), or the whole space; never {0}.
    return true;
  }
  return false;
}

std::vector<Vec3> extreme_rays(std::span<const Vec3> u_in) {
  std::vector<Vec3> u;
  for (const Vec3& v : u_in)
    if (v.norm() > 0) u.push_back(v.normalized());
  std::vector<Vec3> rays;
  for (std::size_t i = 0; i < u.size(); ++i)
    for (std::size_t j = i + 1; j < u.size(); ++j) {
      const Vec3 e = u[i].cross(u[j]);
      if (e.norm() <= kConeTolerance) continue;
      for (const Vec3& cand : {Vec3(e.normalized()), Vec3(-e.normalized())}) {
        bool inside = true;
        for (const Vec3& v : u)
          if (v.dot(cand) < -kConeTolerance) {
            inside = false;
            break;
          }
        if (!inside) continue;
        bool dup = false;
        for (const Vec3& r : rays)
          if ((r - cand).norm() < 1e-7) {
            dup = true;
            break;
          }
        if (!dup) rays.push_back(cand);
      }
    }
  // A pointed cone with interior has no two opposite rays; a cone with a line is not pointed.
  for (std::size_t i = 0; i < rays.size(); ++i)
    for (std::size_t j = i + 1; j < rays.size(); ++j)
      if ((rays[i] + rays[j]).norm() < 1e-7) return {};
  return rays;
}

// ---------------------------------------------------------------------------------------------------
// Convex cells

std::optional<ConvexCell> intersect_halfspaces(std::span<const HalfSpace> halfspaces, double tol) {
  std::vector<blocks::Plane> planes;
  for (const HalfSpace& h : halfspaces) {
    const double len = h.normal.norm();
    if (!(len > 0) || !std::isfinite(h.offset)) return std::nullopt;
    planes.push_back({h.normal / len, h.offset / len});
  }
  ConvexCell cell;
  try {
    // Throws InputError when the region is empty, flat or unbounded: for block theory those are
    // ordinary answers (no block), not input errors.
    cell.shape = blocks::Polyhedron::from_halfspaces(planes, tol);
  } catch (const InputError&) {
    return std::nullopt;
  }
  // Each face keeps the (normalised) input plane it lies on: recover the tag from it.
  for (const blocks::Face& f : cell.shape.faces()) {
    int tag = halfspaces.front().tag;
    for (std::size_t k = 0; k < planes.size(); ++k)
      if (planes[k].normal.dot(f.plane.normal) > 1.0 - 1e-12 && std::abs(planes[k].offset - f.plane.offset) <= tol) {
        tag = halfspaces[k].tag;
        break;
      }
    cell.face_tag.push_back(tag);
  }
  if (cell.shape.volume() <= tol * tol * tol) return std::nullopt;
  return cell;
}

// ---------------------------------------------------------------------------------------------------
// Polygons

double polygon_area(const std::vector<Vec3>& poly) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) s += poly[i].cross(poly[(i + 1) % poly.size()]);
  return 0.5 * s.norm();
}

Vec3 polygon_centroid(const std::vector<Vec3>& poly) {
  if (poly.empty()) return Vec3::Zero();
  Vec3 c = Vec3::Zero();
  double total = 0.0;
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
    const double a = 0.5 * (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]).norm();
    c += a * (poly[0] + poly[i] + poly[i + 1]) / 3.0;
    total += a;
  }
  if (total <= 0) {
    for (const Vec3& p : poly) c += p;
    return c / double(poly.size());
  }
  return c / total;
}

std::vector<Vec3> clip_polygon_positive(const std::vector<Vec3>& poly, const Vec3& g, double a) {
  std::vector<Vec3> out;
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& p = poly[i];
    const Vec3& q = poly[(i + 1) % m];
    const double fp = g.dot(p) + a, fq = g.dot(q) + a;
    if (fp >= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) out.push_back(p + (fp / (fp - fq)) * (q - p));
  }
  return out;
}

namespace {
/// Integral of max(0, a + g.x) over the polygon: clip to the positive part, then area times the value at
/// the area centroid (exact for a linear integrand).
double integrate_ramp(const std::vector<Vec3>& poly, const Vec3& g, double a) {
  const std::vector<Vec3> part = clip_polygon_positive(poly, g, a);
  if (part.size() < 3) return 0.0;
  const double area = polygon_area(part);
  return area * std::max(0.0, a + g.dot(polygon_centroid(part)));
}
}  // namespace

double integrate_pressure(const std::vector<Vec3>& poly, const PressureField& p) {
  double s = integrate_ramp(poly, p.g, p.a);
  // min(cap, r) = r - max(0, r - cap) for r >= 0.
  if (std::isfinite(p.cap)) s -= integrate_ramp(poly, p.g, p.a - p.cap);
  return s;
}

}  // namespace talus::keyblock
