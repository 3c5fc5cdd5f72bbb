#include "keyblock/block_theory.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include <Eigen/Core>

#include "core/error.hpp"
#include "keyblock/geometry.hpp"

namespace talus::keyblock {

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::Falling: return "falling";
    case Mode::Lifting: return "lifting";
    case Mode::SlidingOnePlane: return "sliding_one_plane";
    case Mode::SlidingTwoPlanes: return "sliding_two_planes";
    case Mode::Stable: return "stable";
    case Mode::NotRemovable: return "not_removable";
    case Mode::Toppling: return "toppling";
    case Mode::SlidingToppling: return "sliding_and_toppling";
  }
  return "stable";
}

Equilibrium limit_equilibrium(std::span<const ContactFace> faces, const Vec3& active, const Vec3& passive) {
  Equilibrium eq;
  const double rn = active.norm();
  if (!(rn > 0) || !active.allFinite()) return eq;  // no active force: stable
  const Vec3 r = active;
  const Vec3 rh = r / rn;
  const double tol = kConeTolerance;
  const std::size_t n = faces.size();
  auto finish = [&](double resisting) {
    eq.resisting = resisting;
    eq.fs = eq.driving > 0 ? resisting / eq.driving : std::numeric_limits<double>::infinity();
  };

  // Mode 0: the block leaves every face; it moves along r.
  bool free = true;
  for (const ContactFace& f : faces)
    if (f.inward.dot(rh) < -tol) {
      free = false;
      break;
    }
  if (free) {
    eq.mode = rh.z() < 0 ? Mode::Falling : Mode::Lifting;
    eq.direction = rh;
    eq.driving = rn;
    finish(std::max(0.0, -passive.dot(rh)));
    return eq;
  }

  // Sliding on face i: r presses on i, and its projection on i leaves every other face.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& vi = faces[i].inward;
    const double ri = r.dot(vi);
    if (ri >= -tol * rn) continue;
    const Vec3 s = r - ri * vi;
    const double sn = s.norm();
    if (sn <= tol * rn) continue;  // r normal to the face: it holds the block alone
    const Vec3 sh = s / sn;
    bool ok = true;
    for (std::size_t j = 0; j < n && ok; ++j)
      if (j != i && faces[j].inward.dot(sh) < -tol) ok = false;
    if (!ok) continue;
    const double n_i = std::max(0.0, -ri - passive.dot(vi));
    eq.mode = Mode::SlidingOnePlane;
    eq.sliding_faces = {int(i)};
    eq.normal_reaction = {n_i};
    eq.direction = sh;
    eq.driving = sn;
    finish(n_i * faces[i].tan_friction + faces[i].cohesion_force + std::max(0.0, -passive.dot(sh)));
    return eq;
  }

  // Sliding on faces i and j along their intersection: r = alpha v_i + beta v_j + t s with alpha,
  // beta < 0 (r presses on both), t > 0, and s leaving every other face.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3& vi = faces[i].inward;
      const Vec3& vj = faces[j].inward;
      Vec3 e = vi.cross(vj);
      const double en = e.norm();
      if (en <= tol) continue;  // parallel faces
      e /= en;
      double t = r.dot(e);
      if (t < 0) {
        e = -e;
        t = -t;
      }
      if (t <= tol * rn) continue;
      const double c = vi.dot(vj), det = 1.0 - c * c;
      const double ri = r.dot(vi), rj = r.dot(vj);
      const double alpha = (ri - c * rj) / det, beta = (rj - c * ri) / det;
      if (alpha >= -tol * rn || beta >= -tol * rn) continue;
      bool ok = true;
      for (std::size_t k = 0; k < n && ok; ++k)
        if (k != i && k != j && faces[k].inward.dot(e) < -tol) ok = false;
      if (!ok) continue;
      // The passive force's share of the normal reactions, by the same decomposition.
      const double pi = passive.dot(vi), pj = passive.dot(vj);
      const double n_i = std::max(0.0, -alpha - (pi - c * pj) / det), n_j = std::max(0.0, -beta - (pj - c * pi) / det);
      eq.mode = Mode::SlidingTwoPlanes;
      eq.sliding_faces = {int(i), int(j)};
      eq.normal_reaction = {n_i, n_j};
      eq.direction = e;
      eq.driving = t;
      finish(n_i * faces[i].tan_friction + n_j * faces[j].tan_friction + faces[i].cohesion_force +
             faces[j].cohesion_force + std::max(0.0, -passive.dot(e)));
      return eq;
    }

  // The active force pushes the block into its socket.
  eq.mode = Mode::Stable;
  return eq;
}

std::vector<Vec3> pyramid_normals(std::span<const JointPlane> planes, const std::string& code) {
  if (code.size() != planes.size()) throw InputError("key-block code '" + code + "' does not have one digit per plane");
  std::vector<Vec3> v;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    if (code[i] != '0' && code[i] != '1')
      throw InputError("key-block code '" + code + "' has a digit other than 0 or 1");
    v.push_back(code[i] == '0' ? Vec3(planes[i].normal) : Vec3(-planes[i].normal));
  }
  return v;
}

std::vector<std::string> all_codes(std::size_t planes) {
  if (planes > 12)
    throw InputError("block theory with " + std::to_string(planes) + " planes: at most 12 are supported");
  std::vector<std::string> out;
  for (std::size_t k = 0; k < (std::size_t(1) << planes); ++k) {
    std::string c(planes, '0');
    for (std::size_t i = 0; i < planes; ++i)
      if (k & (std::size_t(1) << (planes - 1 - i))) c[i] = '1';
    out.push_back(std::move(c));
  }
  return out;
}

Pyramid analyze_pyramid(std::span<const JointPlane> planes, const std::string& code, const FreeSurface& surface,
                        const Vec3& active) {
  Pyramid p;
  p.code = code;
  const std::vector<Vec3> v = pyramid_normals(planes, code);
  const bool slab = surface.release.norm() > 0;
  const Vec3 a = slab ? Vec3(surface.release.normalized()) : Vec3::Zero();
  if (slab) {
    // Within the plane a . x = 0: project the constraints onto it (the cone then contains the line
    // along a, and has an interior iff its section by the plane has one).
    std::vector<Vec3> w;
    for (const Vec3& n : v) w.push_back(n - n.dot(a) * a);
    p.empty = !interior_direction(w).has_value();
  } else {
    p.empty = !interior_direction(v).has_value();
  }
  if (surface.tunnel) {
    const std::vector<Vec3> rays = extreme_rays(v);
    auto contains = [&](const Vec3& d) {
      for (const Vec3& n : v)
        if (n.dot(d) < -kConeTolerance) return false;
      return true;
    };
    p.finite = !rays.empty() && !contains(surface.axis) && !contains(-surface.axis);
  } else {
    std::vector<Vec3> bp = v;
    for (const Vec3& o : surface.outward) bp.push_back(-o);
    if (slab) {
      bp.push_back(a);
      bp.push_back(-a);
    }
    p.finite = !cone_is_nonzero(bp);
  }
  p.removable = !p.empty && p.finite;
  if (!p.removable) {
    p.equilibrium.mode = Mode::NotRemovable;
    return p;
  }
  std::vector<ContactFace> faces;
  for (std::size_t i = 0; i < planes.size(); ++i)
    faces.push_back({v[i], std::tan(deg2rad(planes[i].friction_angle)), 0.0});
  if (slab) {
    faces.push_back({a, 0.0, 0.0});
    faces.push_back({-a, 0.0, 0.0});
  }
  p.equilibrium = limit_equilibrium(faces, active);
  return p;
}

std::vector<Pyramid> analyze_pyramids(std::span<const JointPlane> planes, const FreeSurface& surface,
                                      const Vec3& active) {
  std::vector<Pyramid> out;
  for (const std::string& c : all_codes(planes.size())) out.push_back(analyze_pyramid(planes, c, surface, active));
  return out;
}

Vec3 unit_active_direction(const Loads& loads) {
  return loads.down + loads.seismic_coefficient * loads.seismic_direction;
}

namespace {

/// Centroid of the closed polyhedron bounded by `faces` (polygons with outward normals) [m].
Vec3 centroid_of(std::span<const BlockFace> faces) {
  const Vec3 o = faces.front().polygon.front();
  double volume = 0.0;
  Vec3 moment = Vec3::Zero();
  for (const BlockFace& f : faces)
    for (std::size_t k = 1; k + 1 < f.polygon.size(); ++k) {
      const Vec3 a = f.polygon[0] - o, b = f.polygon[k] - o, c = f.polygon[k + 1] - o;
      const double v = a.dot(b.cross(c)) / 6.0;  // signed: the loops' orientation cancels in moment / volume
      volume += v;
      moment += v * (a + b + c) / 4.0;
    }
  return o + moment / volume;
}

/// The pair of vertices shared by two polygons (an edge of both), if any.
std::optional<std::pair<Vec3, Vec3>> shared_edge(const std::vector<Vec3>& p, const std::vector<Vec3>& q, double tol) {
  std::vector<Vec3> common;
  for (const Vec3& a : p)
    for (const Vec3& b : q)
      if ((a - b).norm() <= tol) common.push_back(a);
  if (common.size() < 2) return std::nullopt;
  return std::make_pair(common[0], common[1]);
}

/// Hoek & Bray's saturated wedge: the water force on each face of the two wedge planes (0 and 1),
/// gamma_w h / 2 x area / 3 along its inward normal (the integral of the piecewise-linear pressure that is
/// zero at every vertex of the face and gamma_w h / 2 at the midpoint of the line of intersection).
/// Returns per face (index into `faces`) the water force magnitude [N].
std::vector<double> saturated_wedge_forces(std::span<const BlockFace> faces, const Water& w) {
  std::vector<double> force(faces.size(), 0.0);
  double scale = 0.0;
  for (const BlockFace& f : faces)
    for (const Vec3& v : f.polygon) scale = std::max(scale, v.norm());
  const double tol = 1e-9 * std::max(scale, 1.0);
  std::optional<std::pair<Vec3, Vec3>> line;
  for (const BlockFace& a : faces)
    for (const BlockFace& b : faces)
      if (!line && a.role == FaceRole::Joint && b.role == FaceRole::Joint && a.plane == 0 && b.plane == 1)
        line = shared_edge(a.polygon, b.polygon, tol);
  if (!line)
    throw InputError("", 0, "keyblock.water.model",
                     "the saturated_wedge water model needs a wedge of two joint planes that meet along an edge of "
                     "the block (its line of intersection)");
  const double u_max = w.unit_weight * 0.5 * std::abs(line->first.z() - line->second.z());
  for (std::size_t k = 0; k < faces.size(); ++k)
    if (faces[k].role == FaceRole::Joint && (faces[k].plane == 0 || faces[k].plane == 1))
      force[k] = u_max * polygon_area(faces[k].polygon) / 3.0;
  return force;
}

/// 2D convex hull (Andrew's monotone chain), counter-clockwise.
std::vector<Eigen::Vector2d> hull2(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

/// Toppling check of a block bearing on contact `base` (Hoek & Bray's b/h against tan(psi), for any
/// convex block): where the line of action of the base's reaction through the centroid meets the base
/// plane, against the hull of the base faces. At rest (FS >= 1) the reaction balances the active force, so
/// the line is the active force's (b/h against tan psi for a b x h block on a plane of dip psi); a sliding
/// block (FS < 1) moves without turning only if the reaction, inclined by its friction (resisting / normal
/// force), passes through the centroid (b/h against tan phi: docs/keyblock.md, "Toppling"). FS_t = |F E| /
/// |F X| with F the centroid's normal foot, X the line's point and E where the ray F->X leaves the hull (the
/// restoring over the overturning moment about the edge at E). The block topples when FS_t < 1 and the
/// rotation about that edge moves it away from every other contact face.
void check_toppling(std::span<const BlockFace> faces, const std::vector<ContactFace>& contacts,
                    const std::vector<std::vector<const BlockFace*>>& contact_faces, int base, const Vec3& active,
                    Equilibrium& eq) {
  const std::vector<const BlockFace*>& bf = contact_faces[static_cast<std::size_t>(base)];
  if (bf.empty() || !(active.norm() > 0)) return;
  const Vec3 n = -contacts[static_cast<std::size_t>(base)].inward;  // out of the block through its base
  const bool sliding =
      eq.mode == Mode::SlidingOnePlane && eq.fs < 1.0 && !eq.normal_reaction.empty() && eq.normal_reaction[0] > 0;
  const Vec3 r = sliding ? Vec3((n + (eq.resisting / eq.normal_reaction[0]) * eq.direction).normalized())
                         : Vec3(active.normalized());
  if (!(r.dot(n) > kConeTolerance)) return;
  const Vec3 c = centroid_of(faces);
  const Vec3 p0 = bf.front()->polygon.front();
  const Vec3 x = c + ((p0 - c).dot(n) / r.dot(n)) * r;
  const Vec3 f = c - (c - p0).dot(n) * n;
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  const auto to2 = [&](const Vec3& p) { return Eigen::Vector2d((p - f).dot(e1), (p - f).dot(e2)); };
  std::vector<Eigen::Vector2d> pts;
  for (const BlockFace* face : bf)
    for (const Vec3& v : face->polygon) pts.push_back(to2(v));
  const std::vector<Eigen::Vector2d> h = hull2(pts);
  if (h.size() < 3) return;
  const Eigen::Vector2d d = to2(x);
  double fs = std::numeric_limits<double>::infinity();
  std::size_t pivot = 0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const Eigen::Vector2d a = h[k], b = h[(k + 1) % h.size()];
    const Eigen::Vector2d out(b.y() - a.y(), a.x() - b.x());  // outward normal of a counter-clockwise hull
    const double along = out.dot(d);
    if (!(along > 0)) continue;
    const double ratio = std::max(0.0, out.dot(a)) / along;
    if (ratio < fs) fs = ratio, pivot = k;
  }
  eq.fs_toppling = fs;
  if (!(fs < 1.0)) return;
  // Rotation about the pivot edge, in the sense the active force turns the block.
  const Eigen::Vector2d a2 = h[pivot], b2 = h[(pivot + 1) % h.size()];
  const Vec3 a = f + a2.x() * e1 + a2.y() * e2, b = f + b2.x() * e1 + b2.y() * e2;
  Vec3 w = (b - a).normalized();
  if (w.cross(c - a).dot(r) < 0) w = -w;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (int(k) == base) continue;
    for (const BlockFace* face : contact_faces[k])
      for (const Vec3& v : face->polygon)
        if (w.cross(v - a).dot(contacts[k].inward) < -kConeTolerance * (v - a).norm()) return;  // blocked
  }
  eq.toppling = true;
  if (eq.mode == Mode::Stable || eq.fs >= 1.0) {
    eq.mode = Mode::Toppling;
    eq.direction = w.cross(c - a).normalized();
    eq.fs = fs;
  } else {
    eq.mode = Mode::SlidingToppling;
  }
}

}  // namespace

BlockLoads evaluate_block(std::span<const BlockFace> faces, double volume, std::span<const JointPlane> planes,
                          const Loads& loads) {
  BlockLoads b;
  b.volume = volume;
  b.weight = loads.unit_weight * volume;
  b.joint_area.assign(planes.size(), 0.0);
  b.water_force.assign(planes.size(), 0.0);
  std::vector<Vec3> plane_inward(planes.size(), Vec3::Zero());

  double z_toe = std::numeric_limits<double>::infinity(), z_crack = std::numeric_limits<double>::infinity();
  for (const BlockFace& f : faces)
    for (const Vec3& p : f.polygon) {
      z_toe = std::min(z_toe, p.z());
      if (f.role == FaceRole::Crack) z_crack = std::min(z_crack, p.z());
    }

  const Water& w = loads.water;
  Vec3 water = Vec3::Zero();
  const std::vector<double> saturated =
      w.model == WaterModel::SaturatedWedge ? saturated_wedge_forces(faces, w) : std::vector<double>();
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const BlockFace& f = faces[fi];
    if (f.role == FaceRole::Joint) {
      if (f.plane < 0 || f.plane >= int(planes.size()))
        throw InputError("block face names joint plane " + std::to_string(f.plane) + " which does not exist");
      b.joint_area[f.plane] += polygon_area(f.polygon);
      plane_inward[f.plane] = -f.outward.normalized();
    }
    PressureField pf;
    bool wet = false;
    switch (w.model) {
      case WaterModel::None: break;
      case WaterModel::WaterTable:
        if (f.role == FaceRole::Joint || f.role == FaceRole::Crack) {
          pf.a = w.unit_weight * w.level;
          pf.g = -w.unit_weight * Vec3::UnitZ();
          wet = true;
        }
        break;
      case WaterModel::TensionCrack:
        if (!std::isfinite(z_crack)) break;  // the crack does not bound this block
        if (f.role == FaceRole::Crack) {
          pf.a = w.unit_weight * (z_crack + w.crack_depth);
          pf.g = -w.unit_weight * Vec3::UnitZ();
          wet = true;
        } else if (f.role == FaceRole::Joint) {
          const double dz = z_crack - z_toe;
          if (dz > 1e-12) {
            const double pmax = w.unit_weight * w.crack_depth;
            pf.a = -pmax * z_toe / dz;
            pf.g = pmax / dz * Vec3::UnitZ();
            pf.cap = pmax;
            wet = true;
          }
        }
        break;
      case WaterModel::FacePressure:
        if (f.role == FaceRole::Joint) {
          pf.a = f.plane < int(w.face_pressure.size()) ? w.face_pressure[f.plane] : 0.0;
          wet = true;
        }
        break;
      case WaterModel::SaturatedWedge: wet = saturated[fi] > 0; break;
    }
    if (!wet) continue;
    const double u = w.model == WaterModel::SaturatedWedge ? saturated[fi] : integrate_pressure(f.polygon, pf);
    if (f.role == FaceRole::Joint) b.water_force[f.plane] += u;
    if (f.role == FaceRole::Crack) b.crack_water_force += u;
    water -= u * f.outward.normalized();  // pressure pushes into the block
  }

  b.active = b.weight * loads.down + loads.seismic_coefficient * b.weight * loads.seismic_direction + water;
  for (const Bolt& bolt : loads.bolts) (bolt.passive ? b.passive : b.active) += bolt.capacity * bolt.direction;

  std::vector<ContactFace> contacts;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    if (b.joint_area[i] <= 0) continue;
    contacts.push_back(
        {plane_inward[i], std::tan(deg2rad(planes[i].friction_angle)), planes[i].cohesion * b.joint_area[i]});
    b.contact_plane.push_back(int(i));
  }
  // Frictionless releases: one contact per distinct plane orientation.
  for (const BlockFace& f : faces) {
    if (f.role != FaceRole::Boundary) continue;
    const Vec3 in = -f.outward.normalized();
    bool seen = false;
    for (std::size_t k = b.contact_plane.size(); k < contacts.size(); ++k)
      if (contacts[k].inward.dot(in) > 1.0 - 1e-12) seen = true;
    if (seen) continue;
    contacts.push_back({in, 0.0, 0.0});
  }
  b.equilibrium = limit_equilibrium(contacts, b.active, b.passive);
  // The faces of each contact, for the toppling check of a block bearing on one of them.
  std::vector<std::vector<const BlockFace*>> contact_faces(contacts.size());
  for (const BlockFace& f : faces) {
    if (f.role == FaceRole::Joint) {
      const auto it = std::find(b.contact_plane.begin(), b.contact_plane.end(), f.plane);
      if (it != b.contact_plane.end())
        contact_faces[static_cast<std::size_t>(it - b.contact_plane.begin())].push_back(&f);
    } else if (f.role == FaceRole::Boundary) {
      for (std::size_t k = b.contact_plane.size(); k < contacts.size(); ++k)
        if (contacts[k].inward.dot(-f.outward.normalized()) > 1.0 - 1e-12) contact_faces[k].push_back(&f);
    }
  }
  int base = -1;
  if (b.equilibrium.mode == Mode::SlidingOnePlane) {
    base = b.equilibrium.sliding_faces[0];
  } else if (b.equilibrium.mode == Mode::Stable) {
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (contacts[k].inward.dot(b.active) < -kConeTolerance * b.active.norm()) base = base == -1 ? int(k) : -2;
  }
  if (base >= 0) check_toppling(faces, contacts, contact_faces, base, b.active, b.equilibrium);
  // Report sliding faces as joint-plane indices (-1 for a release).
  for (int& k : b.equilibrium.sliding_faces) k = k < int(b.contact_plane.size()) ? b.contact_plane[k] : -1;
  return b;
}

}  // namespace talus::keyblock
