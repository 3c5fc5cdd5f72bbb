#include "keyblock/screen.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "keyblock/geometry.hpp"

namespace talus::keyblock {

namespace {

std::vector<Vec3> face_polygon(const blocks::Polyhedron& p, std::size_t f) {
  std::vector<Vec3> out;
  for (int i : p.faces()[f].loop) out.push_back(p.vertices()[i]);
  return out;
}

/// Area shared by face `fa` of `a` and face `fb` of `b`, which are coplanar with opposite normals:
/// `fa` clipped by the inner side of every edge of `fb` [m^2].
double shared_area(const blocks::Polyhedron& a, std::size_t fa, const blocks::Polyhedron& b, std::size_t fb) {
  std::vector<Vec3> poly = face_polygon(a, fa);
  const std::vector<Vec3> other = face_polygon(b, fb);
  const Vec3 nb = b.faces()[fb].plane.normal;
  for (std::size_t k = 0; k < other.size() && poly.size() >= 3; ++k) {
    const Vec3& p = other[k];
    const Vec3 e = other[(k + 1) % other.size()] - p;
    const Vec3 g = nb.cross(e);  // points to the inside of `other` (counter-clockwise about nb)
    poly = clip_polygon_positive(poly, g, -g.dot(p));
  }
  return poly.size() >= 3 ? polygon_area(poly) : 0.0;
}

}  // namespace

Screen screen_blocks(const blocks::Model& model, std::span<const JointPlane> set_strength,
                     const JointPlane& default_strength, const Loads& loads, const ScreenSettings& settings) {
  const std::size_t nb = model.blocks.size();
  const double tol = std::max(model.tolerance, 1e-12);
  // has_neighbour[b][f]: face f of block b touches a face of another block.
  std::vector<std::vector<char>> has_neighbour(nb);
  std::vector<blocks::Aabb> box(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    has_neighbour[b].assign(model.blocks[b].faces().size(), 0);
    box[b] = model.blocks[b].bounds();
  }
  // Sweep over x: only blocks whose boxes overlap (within the tolerance) can share a face.
  std::vector<std::size_t> order(nb);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return box[i].min.x() < box[j].min.x(); });
  for (std::size_t oi = 0; oi < nb; ++oi) {
    const std::size_t i = order[oi];
    for (std::size_t oj = oi + 1; oj < nb; ++oj) {
      const std::size_t j = order[oj];
      if (box[j].min.x() > box[i].max.x() + tol) break;
      if ((box[i].min.array() > box[j].max.array() + tol).any() ||
          (box[j].min.array() > box[i].max.array() + tol).any())
        continue;
      const blocks::Polyhedron& A = model.blocks[i];
      const blocks::Polyhedron& B = model.blocks[j];
      for (std::size_t fa = 0; fa < A.faces().size(); ++fa)
        for (std::size_t fb = 0; fb < B.faces().size(); ++fb) {
          const blocks::Plane& pa = A.faces()[fa].plane;
          const blocks::Plane& pb = B.faces()[fb].plane;
          if (pa.normal.dot(pb.normal) > -1.0 + 1e-9 || std::abs(pa.offset + pb.offset) > tol) continue;
          if (shared_area(A, fa, B, fb) > tol * tol) has_neighbour[i][fa] = has_neighbour[j][fb] = 1;
        }
    }
  }

  const double cos_tol = std::cos(deg2rad(settings.normal_tolerance_deg));
  Screen out;
  for (std::size_t b = 0; b < nb; ++b) {
    const blocks::Polyhedron& P = model.blocks[b];
    // Classify faces; contacts are grouped by plane so coplanar faces act as one.
    struct Group {
      Vec3 outward;
      double area = 0.0, tan_area = 0.0, c_area = 0.0;
      int joint_set = -1;
    };
    std::vector<Group> groups;
    std::vector<BlockFace> faces;
    int free_faces = 0, contact_faces = 0;
    for (std::size_t f = 0; f < P.faces().size(); ++f) {
      const blocks::Face& face = P.faces()[f];
      bool free = false;
      double tan_phi = 0.0, c = 0.0;
      int set = -1;
      switch (face.origin) {
        case blocks::FaceOrigin::Excavation: free = true; break;
        case blocks::FaceOrigin::Domain:
          for (const Vec3& n : settings.free_normals)
            if (face.plane.normal.dot(n.normalized()) >= cos_tol) free = true;
          break;
        case blocks::FaceOrigin::Fracture: {
          free = !has_neighbour[b][f];
          const blocks::Fracture* fr = face.fracture >= 0 && face.fracture < FractureId(model.fractures.size())
              ? &model.fractures[face.fracture]
              : nullptr;
          set = fr ? fr->joint_set : -1;
          const JointPlane& s = set >= 0 && set < int(set_strength.size()) ? set_strength[set] : default_strength;
          tan_phi = std::tan(deg2rad(s.friction_angle));
          c = s.cohesion;
          break;
        }
        default: break;  // bonded construction face: holds the block, no strength counted
      }
      BlockFace bf;
      bf.polygon = face_polygon(P, f);
      bf.outward = face.plane.normal;
      if (free) {
        ++free_faces;
        bf.role = FaceRole::Free;
        faces.push_back(std::move(bf));
        continue;
      }
      ++contact_faces;
      const double area = polygon_area(bf.polygon);
      std::size_t g = 0;
      while (g < groups.size() && groups[g].outward.dot(face.plane.normal) < 1.0 - 1e-9) ++g;
      if (g == groups.size()) groups.push_back({face.plane.normal, 0.0, 0.0, 0.0, set});
      groups[g].area += area;
      groups[g].tan_area += tan_phi * area;
      groups[g].c_area += c * area;
      if (groups[g].joint_set != set) groups[g].joint_set = -1;
      bf.role = FaceRole::Joint;
      bf.plane = int(g);
      faces.push_back(std::move(bf));
    }
    if (free_faces == 0) continue;

    std::vector<JointPlane> planes;
    Loads l = loads;
    l.water.face_pressure.clear();
    for (const Group& g : groups) {
      JointPlane jp;
      jp.normal = g.outward;
      jp.friction_angle = g.area > 0 ? rad2deg(std::atan(g.tan_area / g.area)) : 0.0;
      jp.cohesion = g.area > 0 ? g.c_area / g.area : 0.0;
      jp.joint_set = g.joint_set;
      planes.push_back(jp);
      l.water.face_pressure.push_back(g.joint_set >= 0 && g.joint_set < int(loads.water.face_pressure.size())
                                          ? loads.water.face_pressure[g.joint_set]
                                          : 0.0);
    }
    if (l.water.model == WaterModel::TensionCrack) l.water.model = WaterModel::None;

    ScreenedBlock s;
    s.block = int(b);
    s.free_faces = free_faces;
    s.contact_faces = contact_faces;
    const double volume = P.volume();
    std::vector<Vec3> inward;
    for (const Group& g : groups) inward.push_back(-g.outward);
    s.removable = cone_is_nonzero(inward);
    const BlockLoads bl = evaluate_block(faces, volume, planes, l);
    s.volume = volume;
    s.weight = bl.weight;
    if (s.removable) {
      s.equilibrium = bl.equilibrium;
    } else {
      s.equilibrium.mode = Mode::NotRemovable;
    }
    const Mode m = s.equilibrium.mode;
    s.needs_dynamic_check = s.removable && m != Mode::Stable && s.equilibrium.fs < settings.fs_threshold;
    if (s.needs_dynamic_check) out.dynamic_check.push_back(int(b));
    out.exposed.push_back(std::move(s));
  }
  return out;
}

}  // namespace talus::keyblock
