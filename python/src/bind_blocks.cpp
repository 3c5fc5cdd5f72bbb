// talus.Polyhedron, talus.Model, talus.cut: the blocks of blocks/ with numpy views of their vertices.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "blocks/cutter.hpp"
#include "io/case.hpp"

namespace talus::python {

namespace {

using blocks::Model;
using blocks::Polyhedron;

py::array vertices_view(const Polyhedron& p, py::handle owner) {
  const auto& v = p.vertices();
  return view(v.empty() ? nullptr : v[0].data(), v.size(), 3, sizeof(Vec3), owner);
}

template <class T, class F>
py::array_t<T> per_face(const Polyhedron& p, F&& get) {
  std::vector<T> out;
  out.reserve(p.faces().size());
  for (const blocks::Face& f : p.faces()) out.push_back(static_cast<T>(get(f)));
  return copy(out);
}

py::list face_loops(const Polyhedron& p) {
  py::list l;
  for (const blocks::Face& f : p.faces()) l.append(copy(std::vector<std::int32_t>(f.loop.begin(), f.loop.end())));
  return l;
}

py::dict mass_properties(const Polyhedron& p) {
  const blocks::MassProperties mp = p.mass_properties();
  py::dict d;
  d["volume"] = mp.volume;
  d["centroid"] = mp.centroid;
  d["inertia"] = mp.inertia;
  d["principal_moments"] = mp.principal_moments;
  d["principal_axes"] = mp.principal_axes;
  return d;
}

Polyhedron from_halfspaces(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& normals,
                           const Eigen::Ref<const Eigen::VectorXd>& offsets, double tolerance) {
  if (normals.rows() != offsets.size())
    throw InputError("", 0, "",
                     "from_halfspaces: " + std::to_string(normals.rows()) + " normals and " +
                         std::to_string(offsets.size()) + " offsets");
  std::vector<blocks::Plane> planes;
  for (Eigen::Index i = 0; i < normals.rows(); ++i) planes.push_back({normals.row(i).transpose(), offsets[i]});
  return Polyhedron::from_halfspaces(planes, tolerance);
}

std::vector<Vec3> points_of(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& pts) {
  std::vector<Vec3> out;
  for (Eigen::Index i = 0; i < pts.rows(); ++i) out.push_back(pts.row(i).transpose());
  return out;
}

/// The model's mesh as results.h5 stores it (docs/io.md): every block's vertices, its faces as polygon
/// loops into those, and the per-face and per-block data.
py::dict mesh(const Model& m) {
  std::vector<double> vertices, face_fraction, face_normal, volume, centroid;
  std::vector<std::int32_t> loops, face_block, face_fracture, face_joint_set, face_origin;
  std::vector<std::int64_t> vertex_offset{0}, face_offset{0}, loop_offset{0};
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    const Polyhedron& p = m.blocks[b];
    const auto base = static_cast<std::int32_t>(vertices.size() / 3);
    for (const Vec3& v : p.vertices()) vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
    for (const blocks::Face& f : p.faces()) {
      for (int i : f.loop) loops.push_back(base + i);
      loop_offset.push_back(static_cast<std::int64_t>(loops.size()));
      face_block.push_back(static_cast<std::int32_t>(b));
      face_fracture.push_back(f.fracture);
      const bool known = f.fracture >= 0 && static_cast<std::size_t>(f.fracture) < m.fractures.size();
      face_joint_set.push_back(known ? m.fractures[static_cast<std::size_t>(f.fracture)].joint_set : -1);
      face_origin.push_back(static_cast<std::int32_t>(f.origin));
      face_fraction.push_back(f.fracture_fraction);
      face_normal.insert(face_normal.end(), {f.plane.normal.x(), f.plane.normal.y(), f.plane.normal.z()});
    }
    const blocks::MassProperties mp = p.mass_properties();
    volume.push_back(mp.volume);
    centroid.insert(centroid.end(), {mp.centroid.x(), mp.centroid.y(), mp.centroid.z()});
    vertex_offset.push_back(static_cast<std::int64_t>(vertices.size() / 3));
    face_offset.push_back(static_cast<std::int64_t>(face_block.size()));
  }
  py::dict d;
  d["vertices"] = copy(vertices, 3);
  d["vertex_offset"] = copy(vertex_offset);
  d["face_offset"] = copy(face_offset);
  d["loops"] = copy(loops);
  d["loop_offset"] = copy(loop_offset);
  d["face_block"] = copy(face_block);
  d["face_fracture"] = copy(face_fracture);
  d["face_joint_set"] = copy(face_joint_set);
  d["face_origin"] = copy(face_origin);
  d["face_fracture_fraction"] = copy(face_fraction);
  d["face_normal"] = copy(face_normal, 3);
  d["block_volume"] = copy(volume);
  d["block_centroid"] = copy(centroid, 3);
  return d;
}

py::dict fractures(const Model& m) {
  std::vector<std::int32_t> id, set, shape, dfn;
  std::vector<double> normal, offset, center, radius, aperture, persistence;
  for (const blocks::Fracture& f : m.fractures) {
    id.push_back(f.id);
    set.push_back(f.joint_set);
    shape.push_back(static_cast<std::int32_t>(f.shape));
    dfn.push_back(f.dfn);
    normal.insert(normal.end(), {f.plane.normal.x(), f.plane.normal.y(), f.plane.normal.z()});
    offset.push_back(f.plane.offset);
    center.insert(center.end(), {f.center.x(), f.center.y(), f.center.z()});
    radius.push_back(f.radius);
    aperture.push_back(f.aperture);
    persistence.push_back(f.persistence);
  }
  py::dict d;
  d["id"] = copy(id);
  d["joint_set"] = copy(set);
  d["shape"] = copy(shape);
  d["dfn"] = copy(dfn);
  d["normal"] = copy(normal, 3);
  d["offset"] = copy(offset);
  d["center"] = copy(center, 3);
  d["radius"] = copy(radius);
  d["aperture"] = copy(aperture);
  d["persistence"] = copy(persistence);
  return d;
}

py::dict statistics(const Model& m) {
  const blocks::CutStatistics& s = m.stats;
  py::dict d;
  d["intact_volume"] = s.intact_volume;
  d["excavated_volume"] = s.excavated_volume;
  d["slivers_merged"] = s.slivers_merged;
  d["slivers_reported"] = s.slivers_reported;
  d["sliver_blocks"] = copy(std::vector<std::int32_t>(s.sliver_blocks.begin(), s.sliver_blocks.end()));
  d["cuts"] = s.cuts;
  d["volume_total"] = s.volume_total;
  d["volume_min"] = s.volume_min;
  d["volume_max"] = s.volume_max;
  d["faces_total"] = s.faces_total;
  d["cut_seconds"] = s.cut_seconds;
  return d;
}

}  // namespace

void bind_blocks(py::module_& m) {
  py::class_<Polyhedron>(m, "Polyhedron", R"doc(
A convex polyhedral block (blocks::Polyhedron): vertices [m], faces as counter-clockwise loops seen from
outside, outward face planes, and face tags (origin, fracture, open-fracture fraction).)doc")
      .def_static("box", &Polyhedron::box, py::arg("lo"), py::arg("hi"), "Axis-aligned box [lo, hi] [m].")
      .def_static(
          "from_points",
          [](const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& pts, double tolerance) {
            return Polyhedron::from_points(points_of(pts), tolerance);
          },
          py::arg("points"), py::arg("tolerance") = 1e-9, R"doc(
Convex hull of points (N, 3) [m]; coplanar hull triangles within `tolerance` [m] merge into one face.
Raises InputError for coplanar or collinear points.)doc")
      .def_static("from_halfspaces", &from_halfspaces, py::arg("normals"), py::arg("offsets"),
                  py::arg("tolerance") = 1e-9, R"doc(
Intersection of the half-spaces n . x <= d: normals (N, 3), offsets d (N,) [m]. Raises InputError for an
empty, flat or unbounded region.)doc")
      .def_property_readonly(
          "vertices", [](py::object self) { return vertices_view(self.cast<const Polyhedron&>(), self); },
          "Vertices (V, 3) [m]: a read-only view of the C++ array (no copy), valid while the polyhedron lives.")
      .def_property_readonly("faces", &face_loops,
                             "Face loops: a list of int32 arrays of vertex indices, counter-clockwise from outside.")
      .def_property_readonly(
          "face_normals",
          [](const Polyhedron& p) {
            std::vector<double> n;
            for (const blocks::Face& f : p.faces())
              n.insert(n.end(), {f.plane.normal.x(), f.plane.normal.y(), f.plane.normal.z()});
            return copy(n, 3);
          },
          "Outward unit normals of the faces (F, 3).")
      .def_property_readonly(
          "face_offsets",
          [](const Polyhedron& p) { return per_face<double>(p, [](const auto& f) { return f.plane.offset; }); },
          "Plane offsets d of the faces (n . x = d) (F,) [m].")
      .def_property_readonly(
          "face_origin",
          [](const Polyhedron& p) { return per_face<std::int32_t>(p, [](const auto& f) { return f.origin; }); },
          "Where each face came from (F,): 0 domain, 1 excavation, 2 fracture, 3 construction.")
      .def_property_readonly(
          "face_fracture",
          [](const Polyhedron& p) { return per_face<std::int32_t>(p, [](const auto& f) { return f.fracture; }); },
          "Fracture id of each face (F,), -1 for faces not made by a fracture.")
      .def_property_readonly(
          "face_fracture_fraction",
          [](const Polyhedron& p) { return per_face<double>(p, [](const auto& f) { return f.fracture_fraction; }); },
          "Open-fracture fraction of each face (F,) [-]; the rest is bonded rock bridge.")
      .def_property_readonly(
          "face_areas",
          [](const Polyhedron& p) {
            std::vector<double> a;
            for (int f = 0; f < static_cast<int>(p.faces().size()); ++f) a.push_back(p.face_area(f));
            return copy(a);
          },
          "Face areas (F,) [m^2].")
      .def_property_readonly("volume", &Polyhedron::volume, "Volume [m^3].")
      .def_property_readonly(
          "centroid", [](const Polyhedron& p) { return Vec3(p.mass_properties().centroid); }, "Centroid (3,) [m].")
      .def("mass_properties", &mass_properties, R"doc(
Mass properties at unit density: volume [m^3], centroid [m], inertia (3, 3) about the centroid [m^5],
principal_moments (ascending) [m^5], principal_axes (columns). Multiply by the density for kg m^2.)doc")
      .def(
          "bounds",
          [](const Polyhedron& p) {
            const blocks::Aabb b = p.bounds();
            return py::make_tuple(b.min, b.max);
          },
          "Axis-aligned bounds (min, max) [m].")
      .def("transformed", &Polyhedron::transformed, py::arg("rotation"), py::arg("translation"),
           "Rigidly moved copy: x -> R x + t (R a 3x3 rotation, t [m]).")
      .def("validate", &Polyhedron::validate, py::arg("tolerance") = 1e-9,
           "'' when valid, else what is wrong ('face 12 is not planar by 3e-6 m'); tolerance [m].")
      .def(
          "__len__", [](const Polyhedron& p) { return p.faces().size(); }, "Number of faces.")
      .def("__repr__", [](const Polyhedron& p) {
        return "<talus.Polyhedron: " + std::to_string(p.vertices().size()) + " vertices, " +
            std::to_string(p.faces().size()) + " faces, volume " + std::to_string(p.volume()) + " m^3>";
      });

  py::class_<Model>(m, "Model", R"doc(
A cut model (blocks::Model): the blocks with tagged faces, and the fractures. From talus.cut(case) or
Run.model after the 'cut' stage.)doc")
      .def(
          "__len__", [](const Model& md) { return md.blocks.size(); }, "Number of blocks.")
      .def(
          "__getitem__",
          [](const Model& md, py::ssize_t i) -> const Polyhedron& {
            const auto n = static_cast<py::ssize_t>(md.blocks.size());
            if (i < 0) i += n;
            if (i < 0 || i >= n) throw py::index_error("block index out of range");
            return md.blocks[static_cast<std::size_t>(i)];
          },
          py::return_value_policy::reference_internal, py::arg("index"),
          "Block `index` (a Polyhedron that refers into the model; no copy).")
      .def_property_readonly(
          "blocks",
          [](py::object self) {
            const Model& md = self.cast<const Model&>();
            py::list l;
            for (const Polyhedron& p : md.blocks)
              l.append(py::cast(&p, py::return_value_policy::reference_internal, self));
            return l;
          },
          "Every block, as Polyhedrons that refer into the model.")
      .def_property_readonly("mesh", &mesh, R"doc(
The mesh as results.h5 stores it (docs/io.md), copies: vertices (V, 3) [m] block after block,
vertex_offset and face_offset (B+1) (block b owns vertices off[b]:off[b+1], faces likewise), loops
(sum of loop sizes) and loop_offset (F+1) (face f's vertex ids into `vertices`), face_block, face_fracture,
face_joint_set, face_origin (F) int32, face_fracture_fraction (F), face_normal (F, 3), block_volume (B)
[m^3], block_centroid (B, 3) [m].)doc")
      .def_property_readonly("fractures", &fractures, R"doc(
The fractures, arrays of length N: id, joint_set (-1: none), shape (0 persistent, 1 disc, 2 polygon,
3 patches), dfn (-1: none), normal (N, 3) upward unit normal, offset [m] (n . x = offset), center (N, 3)
[m], radius [m] (inf: persistent), aperture [m], persistence [-].)doc")
      .def_property_readonly("statistics", &statistics,
                             "What the cutter reports (blocks::CutStatistics): volumes [m^3], sliver counts, cuts, "
                             "faces_total, cut_seconds [s].")
      .def_property_readonly(
          "tolerance", [](const Model& md) { return md.tolerance; }, "Geometric tolerance of the cutter [m].")
      .def("__repr__", [](const Model& md) {
        return "<talus.Model: " + std::to_string(md.blocks.size()) + " blocks, " + std::to_string(md.fractures.size()) +
            " fractures>";
      });

  m.def(
      "cut",
      [](const io::Case& c) {
        py::gil_scoped_release release;
        return blocks::cut(c.model, c.seed);
      },
      py::arg("case"), R"doc(
Cuts the case's domain by its joint sets, fractures and DFN (the 'cut' stage without writing files);
returns the Model. The GIL is released while cutting.)doc");
}

}  // namespace talus::python
