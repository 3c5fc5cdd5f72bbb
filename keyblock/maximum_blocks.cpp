#include "keyblock/maximum_blocks.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/orientation.hpp"

namespace talus::keyblock {

namespace {

// Half-space tags: >= 0 is a joint plane (index into the analysed planes).
constexpr int kFreeTag = -1;      // slope face, upper face, tunnel perimeter or end face
constexpr int kCrackTag = -2;     // tension crack
constexpr int kReleaseTag = -3;   // frictionless lateral release (planar slide)
constexpr int kInternalTag = -4;  // cut between two pieces of one block (not a real face)

using Vec2 = Eigen::Vector2d;
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Block half-spaces for a joint pyramid with its apex planes through `point`: the block lies on side
/// s_i n_i . (x - point) >= 0 of each plane.
void add_joint_halfspaces(std::span<const JointPlane> planes, const std::string& code, const Vec3& point,
                          std::vector<HalfSpace>& hs) {
  const std::vector<Vec3> v = pyramid_normals(planes, code);
  for (std::size_t i = 0; i < v.size(); ++i) hs.push_back({-v[i], -v[i].dot(point), int(i)});
}

/// Appends the real faces of `cell` to `faces`.
void collect_faces(const ConvexCell& cell, std::vector<BlockFace>& faces) {
  const blocks::Polyhedron& p = cell.shape;
  for (std::size_t f = 0; f < p.faces().size(); ++f) {
    const int tag = cell.face_tag[f];
    if (tag == kInternalTag) continue;
    BlockFace bf;
    for (int i : p.faces()[f].loop) bf.polygon.push_back(p.vertices()[i]);
    bf.outward = p.faces()[f].plane.normal;
    if (tag >= 0) {
      bf.role = FaceRole::Joint;
      bf.plane = tag;
    } else if (tag == kCrackTag) {
      bf.role = FaceRole::Crack;
    } else if (tag == kReleaseTag) {
      bf.role = FaceRole::Boundary;
    } else {
      bf.role = FaceRole::Free;
    }
    faces.push_back(std::move(bf));
  }
}

Loads loads_for(const Loads& loads, const std::string& surface) {
  Loads l = loads;
  l.bolts.clear();
  for (const Bolt& b : loads.bolts)
    if (b.surface.empty() || b.surface == surface) l.bolts.push_back(b);
  return l;
}

/// Finishes a block made of `pieces`: faces, volume, loads and equilibrium.
KeyBlock make_block(std::string surface, std::string code, std::vector<ConvexCell> pieces,
                    std::span<const JointPlane> planes, const Loads& loads) {
  KeyBlock b;
  b.free_surface = std::move(surface);
  b.code = std::move(code);
  b.pieces = std::move(pieces);
  for (const ConvexCell& c : b.pieces) {
    collect_faces(c, b.faces);
    b.volume += c.shape.volume();
  }
  b.loads = evaluate_block(b.faces, b.volume, planes, loads_for(loads, b.free_surface));
  return b;
}

Vec3 horizontal(double azimuth_deg) {
  const double a = deg2rad(azimuth_deg);
  return {std::sin(a), std::cos(a), 0.0};
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Slope

namespace {

struct SlopeFrame {
  Vec3 face_normal, upper_normal, crest;
  std::optional<HalfSpace> crack;
};

std::vector<HalfSpace> slope_halfspaces(const SlopeGeometry& g, const SlopeFrame& fr, const Vec3& along) {
  std::vector<HalfSpace> hs;
  hs.push_back({fr.face_normal, 0.0, kFreeTag});
  hs.push_back({fr.upper_normal, fr.upper_normal.dot(fr.crest), kFreeTag});
  if (fr.crack) hs.push_back(*fr.crack);
  if (g.planes.size() == 1) {
    hs.push_back({along, 0.5 * g.width, kReleaseTag});
    hs.push_back({-along, 0.5 * g.width, kReleaseTag});
  }
  return hs;
}

SlopeFrame slope_frame(const SlopeGeometry& g, double height) {
  SlopeFrame fr;
  fr.face_normal = normal_from_dip(g.face_dip, g.face_dip_direction);
  fr.upper_normal = normal_from_dip(g.upper_dip, g.upper_dip_direction);
  const double tan_face = std::tan(deg2rad(g.face_dip));
  const Vec3 h = horizontal(g.face_dip_direction);
  fr.crest = height * Vec3::UnitZ() - (g.face_dip >= 90.0 ? 0.0 : height / tan_face) * h;
  if (g.tension_crack) {
    Vec3 t = fr.crest - g.crack_distance * h;
    // Put the crack's trace point on the upper face: n_u . (t - crest) = 0.
    if (std::abs(fr.upper_normal.z()) > 1e-12) t.z() -= fr.upper_normal.dot(t - fr.crest) / fr.upper_normal.z();
    const Vec3 nc = normal_from_dip(g.crack_dip, g.crack_dip_direction);
    // Keep the side of the crack the crest is on (the block is in front of the crack).
    double side = nc.dot(fr.crest - t);
    if (std::abs(side) < 1e-12 * std::max(1.0, height)) side = nc.dot(-h);  // crack through the crest
    const Vec3 out = side > 0 ? Vec3(-nc) : nc;
    fr.crack = HalfSpace{out, out.dot(t), kCrackTag};
  }
  return fr;
}

}  // namespace

SlopeGeometry with_hoek_bray_inputs(std::span<const JointPlane> planes, SlopeGeometry g) {
  if (!g.plane1_height && !g.crack_distance_plane1) return g;
  if (g.planes.empty() || g.planes[0] < 0 || g.planes[0] >= int(planes.size()))
    throw InputError("", 0, "keyblock.slope.joint_sets", "plane 1 (the first of joint_sets) does not exist");
  const Vec3 n1 = planes[static_cast<std::size_t>(g.planes[0])].normal;
  // C1 = where plane 1 (through the toe) meets the crest line, for a slope of unit height; everything is
  // homothetic about the toe, so C1 scales with the height.
  const auto crest_point_of_plane1 = [&](double height) {
    const SlopeFrame fr = slope_frame(g, height);
    const Vec3 d = fr.face_normal.cross(fr.upper_normal);
    const double den = n1.dot(d);
    if (std::abs(den) < 1e-12 * d.norm())
      throw InputError("", 0, "keyblock.slope.height_plane1",
                       "plane 1 is parallel to the crest line: it never meets it");
    return Vec3(fr.crest - (n1.dot(fr.crest) / den) * d);
  };
  if (g.plane1_height) {
    const double z1 = crest_point_of_plane1(1.0).z();
    if (!(z1 > 1e-12))
      throw InputError("", 0, "keyblock.slope.height_plane1", "plane 1 meets the crest line below the toe");
    g.height = *g.plane1_height / z1;
  }
  if (g.crack_distance_plane1) {
    const SlopeFrame fr = slope_frame(g, g.height);
    const Vec3 c1 = crest_point_of_plane1(g.height);
    Vec3 u = n1.cross(fr.upper_normal);  // the trace of plane 1 on the upper face
    if (!(u.norm() > 1e-12))
      throw InputError("", 0, "keyblock.slope.tension_crack.distance_plane1", "plane 1 is parallel to the upper face");
    u.normalize();
    if (u.dot(fr.face_normal) > 0) u = -u;  // into the rock, away from the crest
    const Vec3 t = c1 + *g.crack_distance_plane1 * u;
    // The crack's trace point behind the crest P on the face's dip line: Q(d) = P + d w (on the upper face);
    // the crack through T holds Q(d) where nc . (Q(d) - T) = 0.
    const Vec3 h = horizontal(g.face_dip_direction);
    Vec3 w = -h;
    if (std::abs(fr.upper_normal.z()) > 1e-12) w.z() += fr.upper_normal.dot(h) / fr.upper_normal.z();
    const Vec3 nc = normal_from_dip(g.crack_dip, g.crack_dip_direction);
    if (!(std::abs(nc.dot(w)) > 1e-12))
      throw InputError("", 0, "keyblock.slope.tension_crack.distance_plane1",
                       "the crack is parallel to the upper face's dip line behind the crest");
    const double d = nc.dot(t - fr.crest) / nc.dot(w);
    if (!(d >= 0))
      throw InputError("", 0, "keyblock.slope.tension_crack.distance_plane1",
                       "the crack through that point lies in front of the crest");
    g.crack_distance = d;
  }
  g.plane1_height.reset();
  g.crack_distance_plane1.reset();
  return g;
}

Analysis analyze_slope(std::span<const JointPlane> all, const SlopeGeometry& g_in, const Loads& loads) {
  const SlopeGeometry g = with_hoek_bray_inputs(all, g_in);
  if (g.planes.empty() || g.planes.size() > 2)
    throw InputError("slope analysis needs one (planar slide) or two (wedge) slide planes, got " +
                     std::to_string(g.planes.size()));
  if (g.planes.size() == 1 && g.basal_plane >= 0) throw InputError("a basal plane needs a two-plane wedge");
  if (!(g.height > 0)) throw InputError("slope height must be > 0");
  Analysis a;
  std::vector<int> idx = g.planes;
  if (g.basal_plane >= 0) idx.push_back(g.basal_plane);
  for (std::size_t i = 0; i < idx.size(); ++i) {
    if (idx[i] < 0 || idx[i] >= int(all.size()))
      throw InputError("slope plane " + std::to_string(idx[i]) + " does not exist: there are " +
                       std::to_string(all.size()) + " joint sets");
    for (std::size_t j = 0; j < i; ++j)
      if (idx[j] == idx[i]) throw InputError("slope plane " + std::to_string(idx[i]) + " is named twice");
    a.planes.push_back(all[idx[i]]);
  }

  SlopeFrame fr = slope_frame(g, g.height);
  if (fr.upper_normal.dot(-fr.crest) >= -1e-9 * g.height)
    throw InputError("the upper face must lie above the toe: it is steeper than the slope face or dips out of it");

  const Vec3 along = Vec3::UnitZ().cross(horizontal(g.face_dip_direction)).normalized();
  FreeSurface surface{"slope", {fr.face_normal, fr.upper_normal}, false, Vec3::Zero(), Vec3::Zero()};
  if (g.planes.size() == 1) surface.release = along;
  a.surfaces.push_back({surface, analyze_pyramids(a.planes, surface, unit_active_direction(loads))});

  const double size = std::max({g.height, g.crack_distance, g.width, 1.0});
  const double tol = 1e-9 * size;
  auto build = [&](const Pyramid& p, double height) -> std::optional<ConvexCell> {
    const SlopeFrame f = slope_frame(g, height);
    std::vector<HalfSpace> hs = slope_halfspaces(g, f, along);
    if (g.basal_plane < 0) {
      add_joint_halfspaces(a.planes, p.code, Vec3::Zero(), hs);
    } else {
      // Wedge planes through the crest, basal plane through the toe.
      std::vector<HalfSpace> j;
      add_joint_halfspaces(a.planes, p.code, f.crest, j);
      std::vector<HalfSpace> b;
      add_joint_halfspaces(a.planes, p.code, Vec3::Zero(), b);
      j[2] = b[2];
      hs.insert(hs.end(), j.begin(), j.end());
    }
    return intersect_halfspaces(hs, tol);
  };
  for (const Pyramid& p : a.surfaces[0].pyramids) {
    if (!p.removable) continue;
    std::optional<ConvexCell> cell = build(p, g.height);
    if (!cell) continue;
    if (g.max_trace_length > 0) {
      double longest = 0.0;
      const blocks::Polyhedron& s = cell->shape;
      for (std::size_t f = 0; f < s.faces().size(); ++f) {
        if (cell->face_tag[f] != kFreeTag || s.faces()[f].plane.normal.dot(fr.upper_normal) < 1 - 1e-9) continue;
        const auto& loop = s.faces()[f].loop;
        for (std::size_t k = 0; k < loop.size(); ++k)
          longest = std::max(longest, (s.vertices()[loop[k]] - s.vertices()[loop[(k + 1) % loop.size()]]).norm());
      }
      if (longest > g.max_trace_length) {
        cell = build(p, g.height * g.max_trace_length / longest);
        if (!cell) continue;
      }
    }
    std::vector<ConvexCell> pieces;
    pieces.push_back(std::move(*cell));
    a.blocks.push_back(make_block("slope", p.code, std::move(pieces), a.planes, loads));
  }
  return a;
}

// ---------------------------------------------------------------------------------------------------
// Tunnel

std::string section_problem(const std::vector<Vec2>& s) {
  if (s.size() < 3) return "a tunnel section needs at least 3 vertices, got " + std::to_string(s.size());
  for (const Vec2& p : s)
    if (!p.allFinite()) return "a tunnel section vertex is not finite";
  double area = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) area += cross2(s[i], s[(i + 1) % s.size()]);
  area *= 0.5;
  double extent = 0.0;
  for (const Vec2& p : s) extent = std::max(extent, (p - s[0]).norm());
  if (std::abs(area) <= 1e-12 * extent * extent) return "the tunnel section has no area (collinear vertices)";
  const double sg = area > 0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec2 a = s[(i + 1) % s.size()] - s[i], b = s[(i + 2) % s.size()] - s[(i + 1) % s.size()];
    if (a.norm() <= 1e-12 * extent)
      return "tunnel section vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % s.size()) +
          " coincide";
    if (sg * cross2(a, b) < -1e-12 * extent * extent)
      return "the tunnel section is not convex at vertex " + std::to_string((i + 1) % s.size());
  }
  return {};
}

namespace {

struct TunnelFrame {
  Vec3 axis, u, v;
  std::vector<Vec2> section;  // counter-clockwise in (u, v)
  Vec2 centroid;
  double diameter = 0.0;
  Vec3 at(const Vec2& p, double along = 0.0) const { return p.x() * u + p.y() * v + along * axis; }
  Vec2 project(const Vec3& x) const { return {u.dot(x), v.dot(x)}; }
};

TunnelFrame tunnel_frame(const TunnelGeometry& t) {
  TunnelFrame f;
  f.axis = line_from_trend_plunge(t.trend, t.plunge);
  const Vec3 h = f.axis.cross(Vec3::UnitZ());
  f.u = h.norm() > 1e-9 ? Vec3(h.normalized()) : Vec3::UnitX();
  f.v = f.u.cross(f.axis).normalized();
  f.section = t.section;
  double area = 0.0;
  for (std::size_t i = 0; i < f.section.size(); ++i)
    area += cross2(f.section[i], f.section[(i + 1) % f.section.size()]);
  if (area < 0) std::reverse(f.section.begin(), f.section.end());
  f.centroid = Vec2::Zero();
  for (const Vec2& p : f.section) f.centroid += p;
  f.centroid /= double(f.section.size());
  for (const Vec2& p : f.section)
    for (const Vec2& q : f.section) f.diameter = std::max(f.diameter, (p - q).norm());
  return f;
}

/// Part of the convex polygon `poly` with n . y <= c.
std::vector<Vec2> clip2(const std::vector<Vec2>& poly, const Vec2& n, double c) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % poly.size()];
    const double dp = n.dot(p) - c, dq = n.dot(q) - c;
    if (dp <= 0) out.push_back(p);
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out.push_back(p + dp / (dp - dq) * (q - p));
  }
  return out;
}

/// Where the base of a perimeter wedge lies, from the direction of its centre seen from the section's.
std::string perimeter_location(const Vec2& d) {
  const double ang = rad2deg(std::atan2(d.y(), d.x()));  // 0 = right, 90 = up
  if (ang >= 45.0 && ang <= 135.0) return "roof";
  if (ang <= -45.0 && ang >= -135.0) return "floor";
  return std::abs(ang) < 45.0 ? "right_wall" : "left_wall";
}

/// Maximum perimeter wedge of a removable pyramid: the apex is placed where the pyramid's projection
/// along the axis (a pointed 2D cone) circumscribes the section, and the block is the union over the
/// faces it sees of the cone over that face.
std::optional<KeyBlock> perimeter_wedge(std::span<const JointPlane> planes, const std::string& code,
                                        const TunnelFrame& fr, const Loads& loads) {
  const std::vector<Vec3> rays = extreme_rays(pyramid_normals(planes, code));
  if (rays.empty()) return std::nullopt;
  std::vector<Vec2> r2;
  Vec2 mean = Vec2::Zero();
  for (const Vec3& g : rays) {
    const Vec2 p = fr.project(g);
    if (p.norm() <= kConeTolerance) return std::nullopt;  // a ray along the axis: not removable
    r2.push_back(p.normalized());
    mean += r2.back();
  }
  if (mean.norm() <= kConeTolerance) return std::nullopt;
  mean.normalize();
  Vec2 b1 = r2[0], b2 = r2[0];
  double lo = 1e9, hi = -1e9;
  for (const Vec2& p : r2) {
    const double th = std::atan2(cross2(mean, p), mean.dot(p));
    if (th < lo) {
      lo = th;
      b1 = p;
    }
    if (th > hi) {
      hi = th;
      b2 = p;
    }
  }
  if (hi - lo >= kPi - 1e-9 || hi - lo <= 1e-9) return std::nullopt;
  const Vec2 w1(-b1.y(), b1.x()), w2(b2.y(), -b2.x());  // inward normals of the two cone edges
  double m1 = 1e300, m2 = 1e300;
  for (const Vec2& p : fr.section) {
    m1 = std::min(m1, w1.dot(p));
    m2 = std::min(m2, w2.dot(p));
  }
  Eigen::Matrix2d A;
  A << w1.x(), w1.y(), w2.x(), w2.y();
  const Vec2 q2 = A.fullPivLu().solve(Vec2(m1, m2));
  const Vec3 q = fr.at(q2);

  const double tol = 1e-9 * fr.diameter;
  std::vector<ConvexCell> pieces;
  Vec3 base_centre = Vec3::Zero();
  double base_area = 0.0;
  const std::size_t n = fr.section.size();
  for (std::size_t f = 0; f < n; ++f) {
    const Vec2& p0 = fr.section[f];
    const Vec2& p1 = fr.section[(f + 1) % n];
    const Vec2 e = p1 - p0;
    const Vec2 m = Vec2(e.y(), -e.x()).normalized();  // outward (into the rock)
    if (m.dot(q2 - p0) <= tol) continue;              // face not seen from the apex
    const Vec2 A0 = p0 - q2, B0 = p1 - q2;
    const double sg = cross2(A0, B0) > 0 ? 1.0 : -1.0;
    std::vector<HalfSpace> hs;
    add_joint_halfspaces(planes, code, q, hs);
    const Vec3 m3 = fr.at(m);
    hs.push_back({-m3, -m.dot(p0), kFreeTag});  // rock side of the face (where the apex is)
    const Vec2 s0 = sg * Vec2(A0.y(), -A0.x()), s1 = sg * Vec2(-B0.y(), B0.x());
    hs.push_back({fr.at(s0), s0.dot(q2), kInternalTag});
    hs.push_back({fr.at(s1), s1.dot(q2), kInternalTag});
    std::optional<ConvexCell> cell = intersect_halfspaces(hs, tol);
    if (!cell) continue;
    for (std::size_t k = 0; k < cell->face_tag.size(); ++k)
      if (cell->face_tag[k] == kFreeTag) {
        std::vector<Vec3> poly;
        for (int i : cell->shape.faces()[k].loop) poly.push_back(cell->shape.vertices()[i]);
        const double ar = polygon_area(poly);
        base_centre += ar * polygon_centroid(poly);
        base_area += ar;
      }
    pieces.push_back(std::move(*cell));
  }
  if (pieces.empty() || base_area <= 0) return std::nullopt;
  const std::string where = perimeter_location(fr.project(base_centre / base_area) - fr.centroid);
  return make_block(where, code, std::move(pieces), planes, loads);
}

/// Maximum wedge of a removable pyramid on the end face a.x = 0 with the rock on a.x >= 0: the
/// pyramid's section by the face plane, scaled as large as fits in the tunnel section (bisection on the
/// apex distance; the feasible apex positions are an intersection of shifted copies of the section).
std::optional<KeyBlock> end_wedge(std::span<const JointPlane> planes, const std::string& code, const TunnelFrame& fr,
                                  const Vec3& a, const std::string& name, const Loads& loads) {
  const std::vector<Vec3> rays = extreme_rays(pyramid_normals(planes, code));
  if (rays.empty()) return std::nullopt;
  std::vector<Vec2> t0;  // trace vertices per unit apex distance
  for (const Vec3& g : rays) {
    const double ga = -a.dot(g);
    if (ga <= kConeTolerance) return std::nullopt;
    t0.push_back(fr.project(g) / ga);
  }
  double spread = 0.0;
  for (const Vec2& p : t0)
    for (const Vec2& q : t0) spread = std::max(spread, (p - q).norm());
  if (spread <= 0) return std::nullopt;
  const std::size_t n = fr.section.size();
  std::vector<Vec2> normal(n);
  std::vector<double> offset(n);
  for (std::size_t f = 0; f < n; ++f) {
    const Vec2 e = fr.section[(f + 1) % n] - fr.section[f];
    normal[f] = Vec2(e.y(), -e.x()).normalized();
    offset[f] = normal[f].dot(fr.section[f]);
  }
  auto feasible = [&](double h) {
    std::vector<Vec2> poly = fr.section;
    for (const Vec2& t : t0) {
      for (std::size_t f = 0; f < n && poly.size() >= 3; ++f)
        poly = clip2(poly, normal[f], offset[f] - h * normal[f].dot(t));
      poly.erase(
          std::unique(poly.begin(), poly.end(), [](const Vec2& x, const Vec2& y) { return (x - y).norm() < 1e-15; }),
          poly.end());
    }
    return poly;
  };
  double lo = 0.0, hi = 2.0 * fr.diameter / spread;
  for (int it = 0; it < 80 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid).size() >= 3 ? lo : hi) = mid;
  }
  const double h = lo;
  const std::vector<Vec2> at = feasible(h);
  if (at.size() < 3 || h <= 0) return std::nullopt;
  Vec2 q2 = Vec2::Zero();
  for (const Vec2& p : at) q2 += p;
  q2 /= double(at.size());
  // Apex q with a.q = h and projection q2. The frame's (u, v) are orthogonal to the axis and a = +-axis.
  const Vec3 q = fr.at(q2) + h * a;
  std::vector<HalfSpace> hs;
  add_joint_halfspaces(planes, code, q, hs);
  hs.push_back({-a, 0.0, kFreeTag});
  std::optional<ConvexCell> cell = intersect_halfspaces(hs, 1e-9 * fr.diameter);
  if (!cell) return std::nullopt;
  std::vector<ConvexCell> pieces;
  pieces.push_back(std::move(*cell));
  return make_block(name, code, std::move(pieces), planes, loads);
}

}  // namespace

Analysis analyze_tunnel(std::span<const JointPlane> planes, const TunnelGeometry& t, const Loads& loads) {
  if (const std::string why = section_problem(t.section); !why.empty()) throw InputError(why);
  if (planes.size() < 3)
    throw InputError("tunnel analysis needs at least 3 joint sets, got " + std::to_string(planes.size()));
  const TunnelFrame fr = tunnel_frame(t);
  Analysis a;
  a.planes.assign(planes.begin(), planes.end());
  const Vec3 active = unit_active_direction(loads);
  const FreeSurface perimeter{"perimeter", {}, true, fr.axis, Vec3::Zero()};
  const FreeSurface ahead{"end_ahead", {-fr.axis}, false, Vec3::Zero(), Vec3::Zero()};
  const FreeSurface behind{"end_behind", {fr.axis}, false, Vec3::Zero(), Vec3::Zero()};
  for (const FreeSurface& s : {perimeter, ahead, behind})
    a.surfaces.push_back({s, analyze_pyramids(planes, s, active)});
  for (const Pyramid& p : a.surfaces[0].pyramids)
    if (p.removable)
      if (auto b = perimeter_wedge(planes, p.code, fr, loads)) a.blocks.push_back(std::move(*b));
  for (const Pyramid& p : a.surfaces[1].pyramids)
    if (p.removable)
      if (auto b = end_wedge(planes, p.code, fr, fr.axis, "end_ahead", loads)) a.blocks.push_back(std::move(*b));
  for (const Pyramid& p : a.surfaces[2].pyramids)
    if (p.removable)
      if (auto b = end_wedge(planes, p.code, fr, -fr.axis, "end_behind", loads)) a.blocks.push_back(std::move(*b));
  return a;
}

}  // namespace talus::keyblock
