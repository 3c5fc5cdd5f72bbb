#include "keyblock/block_theory.hpp"

#include <algorithm>
#include <cmath>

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
  }
  return "stable";
}

Equilibrium limit_equilibrium(std::span<const ContactFace> faces, const Vec3& active) {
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
    finish(0.0);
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
    eq.mode = Mode::SlidingOnePlane;
    eq.sliding_faces = {int(i)};
    eq.normal_reaction = {-ri};
    eq.direction = sh;
    eq.driving = sn;
    finish(-ri * faces[i].tan_friction + faces[i].cohesion_force);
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
      eq.mode = Mode::SlidingTwoPlanes;
      eq.sliding_faces = {int(i), int(j)};
      eq.normal_reaction = {-alpha, -beta};
      eq.direction = e;
      eq.driving = t;
      finish(-alpha * faces[i].tan_friction - beta * faces[j].tan_friction + faces[i].cohesion_force +
             faces[j].cohesion_force);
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
  for (const BlockFace& f : faces) {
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
    }
    if (!wet) continue;
    const double u = integrate_pressure(f.polygon, pf);
    if (f.role == FaceRole::Joint) b.water_force[f.plane] += u;
    if (f.role == FaceRole::Crack) b.crack_water_force += u;
    water -= u * f.outward.normalized();  // pressure pushes into the block
  }

  b.active = b.weight * loads.down + loads.seismic_coefficient * b.weight * loads.seismic_direction + water;
  for (const Bolt& bolt : loads.bolts) b.active += bolt.capacity * bolt.direction;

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
  b.equilibrium = limit_equilibrium(contacts, b.active);
  // Report sliding faces as joint-plane indices (-1 for a release).
  for (int& k : b.equilibrium.sliding_faces) k = k < int(b.contact_plane.size()) ? b.contact_plane[k] : -1;
  return b;
}

}  // namespace talus::keyblock
