#include "io/results.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "core/version.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5.hpp"

namespace talus::io {

namespace {

constexpr int kXdmfPolygon = 3;  // XDMF Mixed topology cell type code of a polygon (followed by its vertex count)
constexpr int kDiscSides = 48;   // sides of the polygon drawn for a disc fracture

// Area and unit normal of a planar polygon (Newell's method: sum of edge cross products / 2).
std::pair<double, Vec3> polygon_area(const std::vector<Vec3>& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) s += p[i].cross(p[(i + 1) % p.size()]);
  const double twice = s.norm();
  return {0.5 * twice, twice > 0 ? Vec3(s / twice) : Vec3::Zero()};
}

// In-plane frame (u, v) of a plane with unit normal n (right-handed: u x v = n).
std::pair<Vec3, Vec3> plane_frame(const Vec3& n) {
  const Vec3 u = n.unitOrthogonal();
  return {u, n.cross(u)};
}

// Convex polygon of the plane inside the box, counter-clockwise about the plane normal; empty if the
// plane misses the box. Points: intersections of the plane with the 12 box edges.
std::vector<Vec3> plane_in_box(const blocks::Plane& plane, const blocks::Aabb& box) {
  std::vector<Vec3> pts;
  const Vec3 lo = box.min, hi = box.max;
  auto corner = [&](int i) { return Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()); };
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (a & bit) continue;
      const Vec3 p = corner(a), q = corner(a | bit);
      const double dp = plane.signed_distance(p), dq = plane.signed_distance(q);
      if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) continue;
      pts.push_back(p + (q - p) * (dp / (dp - dq)));
    }
  if (pts.size() < 3) return {};
  Vec3 c = Vec3::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  const auto [u, v] = plane_frame(plane.normal);
  std::sort(pts.begin(), pts.end(), [&, u = u, v = v](const Vec3& a, const Vec3& b) {
    return std::atan2((a - c).dot(v), (a - c).dot(u)) < std::atan2((b - c).dot(v), (b - c).dot(u));
  });
  // Drop repeated points (the plane through a box corner or along an edge).
  const double tol = 1e-12 * std::max(1.0, box.size().norm());
  std::vector<Vec3> out;
  for (const auto& p : pts)
    if (out.empty() || (p - out.back()).norm() > tol) out.push_back(p);
  while (out.size() > 1 && (out.front() - out.back()).norm() <= tol) out.pop_back();
  if (out.size() < 3) return {};
  return out;
}

// What ParaView draws for a fracture: its disc or polygon, or its plane clipped to the model bounds.
std::vector<Vec3> fracture_outline(const blocks::Fracture& f, const blocks::Aabb& bounds) {
  switch (f.shape) {
    case blocks::FractureShape::Disc: {
      const auto [u, v] = plane_frame(f.plane.normal);
      std::vector<Vec3> p;
      for (int k = 0; k < kDiscSides; ++k) {
        const double a = 2 * M_PI * k / kDiscSides;
        p.push_back(f.center + f.radius * (std::cos(a) * u + std::sin(a) * v));
      }
      return p;
    }
    case blocks::FractureShape::Polygon: return f.polygon;
    case blocks::FractureShape::Persistent:
    case blocks::FractureShape::Patches: return plane_in_box(f.plane, bounds);
  }
  return {};
}

bool valid_field_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_';
  });
}

std::string dims_text(const h5::Dims& d) {
  std::string s;
  for (auto x : d) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

template <class T>
std::span<const T> span_of(const std::vector<T>& v) {
  return std::span<const T>(v.data(), v.size());
}

}  // namespace

std::string snapshot_group(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "/snapshots/%06zu", k);
  return buf;
}

ResultsWriter::ResultsWriter(std::filesystem::path dir, const blocks::Model& model, const std::string& case_name)
    : h5_(dir / "results.h5"), xdmf_(dir / "results.xdmf") {
  blocks_ = model.blocks.size();
  fractures_ = model.fractures.size();
  std::vector<std::int32_t> topology, face_block, face_fracture, face_joint_set, face_origin, block_faces, block_sliver;
  std::vector<std::int64_t> vertex_offset{0}, face_offset{0};
  std::vector<double> face_fraction, face_area, face_normal, block_volume, face_block_volume;
  blocks::Aabb bounds;
  for (std::size_t b = 0; b < blocks_; ++b) {
    const blocks::Polyhedron& poly = model.blocks[b];
    const auto base = static_cast<std::int32_t>(ref_vertices_.size() / 3);
    for (const Vec3& v : poly.vertices()) {
      ref_vertices_.insert(ref_vertices_.end(), {v.x(), v.y(), v.z()});
      vertex_block_.push_back(static_cast<int>(b));
      bounds.extend(v);
    }
    const blocks::MassProperties mp = poly.mass_properties();
    ref_centroids_.insert(ref_centroids_.end(), {mp.centroid.x(), mp.centroid.y(), mp.centroid.z()});
    block_volume.push_back(mp.volume);
    for (const blocks::Face& f : poly.faces()) {
      topology.push_back(kXdmfPolygon);
      topology.push_back(static_cast<std::int32_t>(f.loop.size()));
      std::vector<Vec3> pts;
      for (int i : f.loop) {
        topology.push_back(base + i);
        pts.push_back(poly.vertices()[static_cast<std::size_t>(i)]);
      }
      const auto [area, normal] = polygon_area(pts);
      (void)normal;  // the stored normal is the face plane's (exact), not the polygon estimate
      face_area.push_back(area);
      face_normal.insert(face_normal.end(), {f.plane.normal.x(), f.plane.normal.y(), f.plane.normal.z()});
      face_block.push_back(static_cast<std::int32_t>(b));
      face_block_.push_back(static_cast<int>(b));
      face_fracture.push_back(static_cast<std::int32_t>(f.fracture));
      const bool known = f.fracture >= 0 && static_cast<std::size_t>(f.fracture) < fractures_;
      face_joint_set.push_back(known ? model.fractures[static_cast<std::size_t>(f.fracture)].joint_set : -1);
      face_origin.push_back(static_cast<std::int32_t>(f.origin));
      face_fraction.push_back(f.fracture_fraction);
      face_block_volume.push_back(mp.volume);
    }
    block_faces.push_back(static_cast<std::int32_t>(poly.faces().size()));
    vertex_offset.push_back(static_cast<std::int64_t>(ref_vertices_.size() / 3));
    face_offset.push_back(static_cast<std::int64_t>(face_block.size()));
  }
  block_sliver.assign(blocks_, 0);
  for (int s : model.stats.sliver_blocks)
    if (s >= 0 && static_cast<std::size_t>(s) < blocks_) block_sliver[static_cast<std::size_t>(s)] = 1;
  vertices_ = ref_vertices_.size() / 3;
  faces_ = face_block.size();
  topology_size_ = topology.size();

  // Fractures: parameters of all, outlines of those that cross the model bounds.
  std::vector<std::int32_t> fr_id, fr_set, fr_shape, fr_dfn, out_topology, out_fracture, out_set;
  std::vector<double> fr_normal, fr_offset, fr_center, fr_radius, fr_aperture, fr_persistence, out_vertices,
      out_aperture;
  for (const blocks::Fracture& f : model.fractures) {
    fr_id.push_back(static_cast<std::int32_t>(f.id));
    fr_set.push_back(f.joint_set);
    fr_shape.push_back(static_cast<std::int32_t>(f.shape));
    fr_dfn.push_back(f.dfn);
    fr_normal.insert(fr_normal.end(), {f.plane.normal.x(), f.plane.normal.y(), f.plane.normal.z()});
    fr_offset.push_back(f.plane.offset);
    fr_center.insert(fr_center.end(), {f.center.x(), f.center.y(), f.center.z()});
    fr_radius.push_back(f.radius);
    fr_aperture.push_back(f.aperture);
    fr_persistence.push_back(f.persistence);
    if (blocks_ == 0) continue;
    const std::vector<Vec3> outline = fracture_outline(f, bounds);
    if (outline.size() < 3) continue;
    out_topology.push_back(kXdmfPolygon);
    out_topology.push_back(static_cast<std::int32_t>(outline.size()));
    for (const Vec3& p : outline) {
      out_topology.push_back(static_cast<std::int32_t>(out_vertices.size() / 3));
      out_vertices.insert(out_vertices.end(), {p.x(), p.y(), p.z()});
    }
    out_fracture.push_back(static_cast<std::int32_t>(f.id));
    out_set.push_back(f.joint_set);
    out_aperture.push_back(f.aperture);
  }
  fracture_vertices_ = out_vertices.size() / 3;
  fracture_topology_size_ = out_topology.size();
  fracture_outlines_ = out_fracture.size();
  const std::size_t outlines = fracture_outlines_;

  {
    // The file is built in memory and written by close() in one atomic, checked write.
    h5::File f = h5::File::create(h5_);
    f.set_attribute("talus_version", kVersion);
    f.set_attribute("case", case_name);
    f.set_attribute("block_count", static_cast<std::int64_t>(blocks_));
    f.set_attribute("face_count", static_cast<std::int64_t>(faces_));
    f.set_attribute("fracture_count", static_cast<std::int64_t>(fractures_));
    f.set_attribute("snapshot_count", std::int64_t{0});
    f.set_attribute("tolerance", model.tolerance);
    f.write("mesh/vertices", span_of(ref_vertices_), {vertices_, 3});
    f.set_attribute("unit", "m", "mesh/vertices");
    f.write("mesh/topology", span_of(topology), {topology_size_});
    f.write("mesh/face_block", span_of(face_block), {faces_});
    f.write("mesh/face_fracture", span_of(face_fracture), {faces_});
    f.write("mesh/face_joint_set", span_of(face_joint_set), {faces_});
    f.write("mesh/face_origin", span_of(face_origin), {faces_});
    f.set_attribute("meaning", "0 domain, 1 excavation, 2 fracture, 3 construction", "mesh/face_origin");
    f.write("mesh/face_fracture_fraction", span_of(face_fraction), {faces_});
    f.write("mesh/face_area", span_of(face_area), {faces_});
    f.set_attribute("unit", "m^2", "mesh/face_area");
    f.write("mesh/face_normal", span_of(face_normal), {faces_, 3});
    f.write("mesh/face_block_volume", span_of(face_block_volume), {faces_});
    f.set_attribute("unit", "m^3", "mesh/face_block_volume");
    f.write("blocks/volume", span_of(block_volume), {blocks_});
    f.set_attribute("unit", "m^3", "blocks/volume");
    f.write("blocks/centroid", span_of(ref_centroids_), {blocks_, 3});
    f.set_attribute("unit", "m", "blocks/centroid");
    f.write("blocks/face_count", span_of(block_faces), {blocks_});
    f.write("blocks/sliver", span_of(block_sliver), {blocks_});
    f.write("blocks/vertex_offset", span_of(vertex_offset), {blocks_ + 1});
    f.write("blocks/face_offset", span_of(face_offset), {blocks_ + 1});
    f.write("fractures/id", span_of(fr_id), {fractures_});
    f.write("fractures/joint_set", span_of(fr_set), {fractures_});
    f.write("fractures/shape", span_of(fr_shape), {fractures_});
    f.set_attribute("meaning", "0 persistent, 1 disc, 2 polygon, 3 patches", "fractures/shape");
    f.write("fractures/dfn", span_of(fr_dfn), {fractures_});
    f.write("fractures/normal", span_of(fr_normal), {fractures_, 3});
    f.write("fractures/offset", span_of(fr_offset), {fractures_});
    f.write("fractures/center", span_of(fr_center), {fractures_, 3});
    f.write("fractures/radius", span_of(fr_radius), {fractures_});
    f.write("fractures/aperture", span_of(fr_aperture), {fractures_});
    f.write("fractures/persistence", span_of(fr_persistence), {fractures_});
    f.write("fractures/outline/vertices", span_of(out_vertices), {fracture_vertices_, 3});
    f.write("fractures/outline/topology", span_of(out_topology), {fracture_topology_size_});
    f.write("fractures/outline/fracture", span_of(out_fracture), {outlines});
    f.write("fractures/outline/joint_set", span_of(out_set), {outlines});
    f.write("fractures/outline/aperture", span_of(out_aperture), {outlines});
    f.create_group("snapshots");
    f.close();
  }
  write_xdmf();
}

void ResultsWriter::add_snapshot(double time, std::span<const double> centroids, std::span<const double> rotations,
                                 const std::vector<BlockField>& given) {
  if (!centroids.empty() && centroids.size() != 3 * blocks_)
    throw std::invalid_argument("add_snapshot: " + std::to_string(centroids.size()) + " centroid values for " +
                                std::to_string(blocks_) + " blocks (3 per block expected)");
  if (!rotations.empty() && rotations.size() != 4 * blocks_)
    throw std::invalid_argument("add_snapshot: " + std::to_string(rotations.size()) + " rotation values for " +
                                std::to_string(blocks_) + " blocks (4 per block expected)");
  if (!std::isfinite(time)) throw std::invalid_argument("add_snapshot: time is not finite");
  // With centroids, every snapshot also holds the blocks' displacements c - c0 (ParaView colours by it).
  std::vector<BlockField> fields = given;
  const bool has_displacement =
      std::any_of(given.begin(), given.end(), [](const BlockField& f) { return f.name == "displacement"; });
  if (!centroids.empty() && !has_displacement) {
    BlockField d{"displacement", "m", 3, std::vector<double>(3 * blocks_)};
    for (std::size_t i = 0; i < 3 * blocks_; ++i) d.values[i] = centroids[i] - ref_centroids_[i];
    fields.push_back(std::move(d));
  }
  SnapshotInfo info;
  for (const BlockField& fd : fields) {
    if (!valid_field_name(fd.name))
      throw std::invalid_argument("add_snapshot: field name '" + fd.name + "' is not [A-Za-z0-9_]+");
    if (fd.components != 1 && fd.components != 3)
      throw std::invalid_argument("add_snapshot: field '" + fd.name + "' must have 1 or 3 components");
    if (fd.values.size() != static_cast<std::size_t>(fd.components) * blocks_)
      throw std::invalid_argument("add_snapshot: field '" + fd.name + "' has " + std::to_string(fd.values.size()) +
                                  " values for " + std::to_string(blocks_) + " blocks");
    for (const auto& [n, c] : info.fields) {
      (void)c;
      if (n == fd.name) throw std::invalid_argument("add_snapshot: field '" + fd.name + "' given twice");
    }
    info.fields.emplace_back(fd.name, fd.components);
  }

  // Moved vertices: x = c + R (v - c0).
  std::vector<Mat3> rot(blocks_, Mat3::Identity());
  for (std::size_t b = 0; b < blocks_ && !rotations.empty(); ++b) {
    Eigen::Quaterniond q(rotations[4 * b], rotations[4 * b + 1], rotations[4 * b + 2], rotations[4 * b + 3]);
    const double n = q.norm();
    if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-6)
      throw std::invalid_argument("add_snapshot: rotation of block " + std::to_string(b) +
                                  " is not a unit quaternion (norm " + std::to_string(n) + ")");
    rot[b] = q.normalized().toRotationMatrix();
  }
  std::vector<double> moved(ref_vertices_.size());
  for (std::size_t i = 0; i < vertices_; ++i) {
    const std::size_t b = static_cast<std::size_t>(vertex_block_[i]);
    const Vec3 c0(ref_centroids_[3 * b], ref_centroids_[3 * b + 1], ref_centroids_[3 * b + 2]);
    const Vec3 c = centroids.empty() ? c0 : Vec3(centroids[3 * b], centroids[3 * b + 1], centroids[3 * b + 2]);
    const Vec3 v(ref_vertices_[3 * i], ref_vertices_[3 * i + 1], ref_vertices_[3 * i + 2]);
    const Vec3 x = c + rot[b] * (v - c0);
    moved[3 * i] = x.x();
    moved[3 * i + 1] = x.y();
    moved[3 * i + 2] = x.z();
  }

  // Read the complete file into memory, append there, then replace the original in one atomic write:
  // the old file stays intact until the new one is complete.
  const std::size_t k = times_.size();
  std::vector<double> times = times_;
  times.push_back(time);
  {
    h5::File f = h5::File::open(h5_, true);
    const std::string g = snapshot_group(k).substr(1);
    f.create_group(g);
    f.set_attribute("time", time, g);
    f.write(g + "/vertices", span_of(moved), {vertices_, 3});
    std::vector<double> cen(centroids.begin(), centroids.end());
    if (cen.empty()) cen = ref_centroids_;
    f.write(g + "/centroid", span_of(cen), {blocks_, 3});
    if (!rotations.empty()) f.write(g + "/rotation", rotations, {blocks_, 4});
    for (const BlockField& fd : fields) {
      const auto c = static_cast<std::size_t>(fd.components);
      h5::Dims block_dims{blocks_}, face_dims{faces_};
      if (c == 3) {
        block_dims.push_back(3);
        face_dims.push_back(3);
      }
      f.write(g + "/block/" + fd.name, span_of(fd.values), block_dims);
      std::vector<double> per_face(c * faces_);
      for (std::size_t i = 0; i < faces_; ++i)
        for (std::size_t j = 0; j < c; ++j)
          per_face[c * i + j] = fd.values[c * static_cast<std::size_t>(face_block_[i]) + j];
      f.write(g + "/face/" + fd.name, span_of(per_face), face_dims);
      if (!fd.unit.empty()) {
        f.set_attribute("unit", fd.unit, g + "/block/" + fd.name);
        f.set_attribute("unit", fd.unit, g + "/face/" + fd.name);
      }
    }
    if (f.exists("snapshots/time")) f.remove("snapshots/time");
    f.write("snapshots/time", span_of(times), {times.size()});
    f.set_attribute("unit", "s", "snapshots/time");
    f.set_attribute("snapshot_count", static_cast<std::int64_t>(times.size()));
    f.close();
  }
  times_ = std::move(times);
  snapshots_.push_back(std::move(info));
  write_xdmf();
}

void ResultsWriter::write_xdmf() const {
  const std::string h5 = h5_.filename().string();
  std::ostringstream x;
  x.precision(17);
  auto item = [&](const std::string& indent, const h5::Dims& d, bool is_int, const std::string& path) {
    x << indent << "<DataItem Dimensions=\"" << dims_text(d) << "\" NumberType=\"" << (is_int ? "Int" : "Float")
      << "\" Precision=\"" << (is_int ? 4 : 8) << "\" Format=\"HDF\">" << h5 << ":" << path << "</DataItem>\n";
  };
  auto attribute = [&](const std::string& indent, const std::string& name, std::size_t n, int comps, bool is_int,
                       const std::string& path) {
    x << indent << "<Attribute Name=\"" << name << "\" AttributeType=\"" << (comps == 3 ? "Vector" : "Scalar")
      << "\" Center=\"Cell\">\n";
    h5::Dims d{n};
    if (comps == 3) d.push_back(3);
    item(indent + "  ", d, is_int, path);
    x << indent << "</Attribute>\n";
  };
  // One uniform grid of the block faces; `geometry` is the vertex dataset, `snapshot` its index or -1.
  auto block_grid = [&](const std::string& indent, const std::string& name, const std::string& geometry,
                        long snapshot) {
    x << indent << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n";
    const std::string in = indent + "  ";
    if (snapshot >= 0) x << in << "<Time Value=\"" << times_[static_cast<std::size_t>(snapshot)] << "\"/>\n";
    x << in << "<Topology TopologyType=\"Mixed\" NumberOfElements=\"" << faces_ << "\">\n";
    item(in + "  ", {topology_size_}, true, "/mesh/topology");
    x << in << "</Topology>\n" << in << "<Geometry GeometryType=\"XYZ\">\n";
    item(in + "  ", {vertices_, 3}, false, geometry);
    x << in << "</Geometry>\n";
    attribute(in, "block", faces_, 1, true, "/mesh/face_block");
    attribute(in, "joint_set", faces_, 1, true, "/mesh/face_joint_set");
    attribute(in, "fracture", faces_, 1, true, "/mesh/face_fracture");
    attribute(in, "origin", faces_, 1, true, "/mesh/face_origin");
    attribute(in, "fracture_fraction", faces_, 1, false, "/mesh/face_fracture_fraction");
    attribute(in, "block_volume", faces_, 1, false, "/mesh/face_block_volume");
    if (snapshot >= 0)
      for (const auto& [n, c] : snapshots_[static_cast<std::size_t>(snapshot)].fields)
        attribute(in, n, faces_, c, false, snapshot_group(static_cast<std::size_t>(snapshot)) + "/face/" + n);
    x << indent << "</Grid>\n";
  };

  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  if (times_.empty()) {
    block_grid("    ", "blocks", "/mesh/vertices", -1);
  } else {
    x << "    <Grid Name=\"blocks\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < times_.size(); ++k)
      block_grid("      ", "blocks_" + snapshot_group(k).substr(11), snapshot_group(k) + "/vertices",
                 static_cast<long>(k));
    x << "    </Grid>\n";
  }
  if (fracture_outlines_ > 0) {
    const std::size_t n = fracture_outlines_;
    x << "    <Grid Name=\"fractures\" GridType=\"Uniform\">\n";
    x << "      <Topology TopologyType=\"Mixed\" NumberOfElements=\"" << n << "\">\n";
    item("        ", {fracture_topology_size_}, true, "/fractures/outline/topology");
    x << "      </Topology>\n      <Geometry GeometryType=\"XYZ\">\n";
    item("        ", {fracture_vertices_, 3}, false, "/fractures/outline/vertices");
    x << "      </Geometry>\n";
    attribute("      ", "fracture", n, 1, true, "/fractures/outline/fracture");
    attribute("      ", "joint_set", n, 1, true, "/fractures/outline/joint_set");
    attribute("      ", "aperture", n, 1, false, "/fractures/outline/aperture");
    x << "    </Grid>\n";
  }
  x << "  </Domain>\n</Xdmf>\n";
  write_file_atomic(xdmf_, x.str());
}

}  // namespace talus::io
