#include "engine/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace talus::engine {

Mat3 rotation_xyz_deg(const Vec3& r) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(deg2rad(r.z()), Vec3::UnitZ()) * AngleAxisd(deg2rad(r.y()), Vec3::UnitY()) *
          AngleAxisd(deg2rad(r.x()), Vec3::UnitX()))
      .toRotationMatrix();
}

namespace {

/// Convex hull of a case block's vertices, with errors prefixed by `what`.
blocks::Polyhedron hull(const std::vector<Vec3>& points, const std::string& what) {
  if (points.size() < 4)
    throw InputError(what + ": a polyhedron needs at least 4 vertices, got " + std::to_string(points.size()));
  double scale = 0.0;
  for (const Vec3& p : points) {
    if (!std::isfinite(p.squaredNorm())) throw InputError(what + ": non-finite vertex coordinate");
    scale = std::max(scale, (p - points[0]).norm());
  }
  try {
    return blocks::Polyhedron::from_points(points, 1e-9 * scale);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

}  // namespace

blocks::Polyhedron block_shape(const BlockSettings& b, int index) {
  const std::string what = "block[" + std::to_string(index) + "]" + (b.name.empty() ? "" : " '" + b.name + "'");
  blocks::Polyhedron shape;
  switch (b.shape) {
    case BlockShape::Box:
      if (!(b.size.minCoeff() > 0) || !std::isfinite(b.size.squaredNorm()))
        throw InputError(what + ": key 'size': every edge length must be > 0");
      shape = blocks::Polyhedron::box(-0.5 * b.size, 0.5 * b.size);
      break;
    case BlockShape::Prism: {
      if (!(b.height > 0) || !std::isfinite(b.height)) throw InputError(what + ": key 'height': must be > 0");
      std::vector<Vec3> pts;
      for (const Vec3& v : b.vertices) {
        pts.emplace_back(v.x(), v.y(), 0.0);
        pts.emplace_back(v.x(), v.y(), b.height);
      }
      if (b.vertices.size() < 3) throw InputError(what + ": key 'vertices': a prism needs at least 3 base vertices");
      shape = hull(pts, what + ": key 'vertices'");
      // The hull of a non-convex base would silently differ from what was asked for.
      if (static_cast<std::size_t>(shape.vertices().size()) != pts.size())
        throw InputError(what +
                         ": key 'vertices': the base polygon must be convex with no repeated or collinear vertices");
      break;
    }
    case BlockShape::Polyhedron: shape = hull(b.vertices, what + ": key 'vertices'"); break;
  }
  const blocks::MassProperties mp = shape.mass_properties();
  if (!(mp.volume > 0)) throw InputError(what + ": the block has no volume");
  const Mat3 R = rotation_xyz_deg(b.rotation);
  return shape.transformed(R, b.position - R * mp.centroid);
}

World build_world(const std::vector<BlockSettings>& blocks, const RockSettings& rock, const Vec3& gravity) {
  World w(gravity);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const BlockSettings& b = blocks[i];
    BodyDefinition d;
    d.shape = block_shape(b, static_cast<int>(i));
    d.density = b.density > 0 ? b.density : rock.density;
    d.fixed = b.fixed;
    d.velocity = b.velocity;
    d.angular_velocity = b.angular_velocity * (kPi / 180.0);
    d.applied_force = b.force;
    d.name = b.name.empty() ? "block" + std::to_string(i) : b.name;
    w.add_body(d);
  }
  return w;
}

World build_world(const blocks::Model& model, const RockSettings& rock, const Vec3& gravity,
                  const BlockConditions& conditions) {
  if (conditions.fixed.size() != model.blocks.size() || conditions.roller_normals.size() != model.blocks.size())
    throw InputError("boundary conditions given for " + std::to_string(conditions.fixed.size()) +
                     " blocks, the model has " + std::to_string(model.blocks.size()));
  World w(gravity);
  for (std::size_t i = 0; i < model.blocks.size(); ++i) {
    BodyDefinition d;
    d.shape = model.blocks[i];
    d.density = rock.density;
    d.name = "block" + std::to_string(i);
    d.fixed = conditions.fixed[i] != 0;
    d.roller_normals = conditions.roller_normals[i];
    w.add_body(d);
  }
  return w;
}

BoundaryFaceLoad face_load(const BoundarySettings& b, BodyId body, int face) {
  BoundaryFaceLoad l;
  l.body = body;
  l.face = face;
  l.kind = b.kind;
  l.traction = b.traction;
  l.pressure = b.pressure;
  l.stress = b.stress;
  return l;
}

std::vector<BoundaryFaceLoad> select_boundary_faces(const World& world,
                                                    const std::vector<BoundarySettings>& boundaries) {
  const double cos_tol = std::cos(deg2rad(1.0));
  std::vector<BoundaryFaceLoad> loads;
  for (const BoundarySettings& b : boundaries) {
    const Vec3 n = b.normal.normalized();
    if (!(b.normal.norm() > 0) || !n.allFinite())
      throw InputError(b.file, b.line, b.key, "the plane normal must be a non-zero vector");
    std::size_t selected = 0;
    for (BodyId i = 0; i < world.body_count(); ++i) {
      const blocks::Polyhedron shape = world.world_shape(i);
      for (std::size_t f = 0; f < shape.faces().size(); ++f) {
        const blocks::Face& face = shape.faces()[f];
        if (!(face.plane.normal.dot(n) >= cos_tol)) continue;
        bool in_plane = true;
        for (int v : face.loop)
          if (std::abs((shape.vertices()[v] - b.point).dot(n)) > b.tolerance) {
            in_plane = false;
            break;
          }
        if (!in_plane) continue;
        loads.push_back(face_load(b, i, static_cast<int>(f)));
        ++selected;
      }
    }
    if (selected == 0) {
      std::ostringstream msg;
      msg << "the plane through (" << b.point.x() << ", " << b.point.y() << ", " << b.point.z() << ") with normal ("
          << b.normal.x() << ", " << b.normal.y() << ", " << b.normal.z()
          << ") selects no block face (a face must lie within " << b.tolerance
          << " m of the plane with its outward normal within 1 degree of `normal`)";
      throw InputError(b.file, b.line, b.key, msg.str());
    }
  }
  return loads;
}

}  // namespace talus::engine
