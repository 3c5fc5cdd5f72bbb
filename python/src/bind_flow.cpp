// talus.FlowResults, talus.FlowNetwork, talus.PermeabilityTensor, talus.flow: the flow layer (flow/) with
// numpy views of its arrays, and re-solves with new apertures on the same network and discretisation.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <ctime>
#include <memory>
#include <mutex>

#include "app/stage.hpp"
#include "bindings.hpp"
#include "blocks/cutter.hpp"
#include "core/timer.hpp"
#include "flow/flow.hpp"
#include "io/case.hpp"

namespace talus::python {

namespace {

/// What a flow run shares with every re-solve on it: the network, discretisation and boundary (in `run`),
/// the settings it ran with, and the linear systems of the re-solves, built at the first and then only
/// refilled (FlowSystem::set_transmissivity keeps the pattern, the slots and the symbolic analysis).
struct FlowModel {
  std::shared_ptr<const flow::FlowRun> run;
  flow::FlowSettings settings;
  std::mutex mutex;  ///< one re-solve at a time on the shared systems
  std::unique_ptr<flow::FlowSystem> faces, tensor;
  flow::Fluid fluid() const { return {settings.viscosity, settings.density, settings.gravity}; }
};

/// One solution on a model's network. `fields` is the model's run itself, or for a re-solve a FlowRun of
/// which only the solution members are set (apertures, transmissivity, faces, face_inflow, percolates,
/// tensor, solver, solve times, warnings); geometry is always read from the model's run.
struct FlowResults {
  std::shared_ptr<FlowModel> model;
  std::shared_ptr<const flow::FlowRun> fields;
  const flow::FlowRun& geometry() const { return *model->run; }
  const flow::Discretisation& disc() const { return model->run->disc; }
};

struct FlowNetwork {
  std::shared_ptr<FlowModel> model;
  const flow::Network& net() const { return model->run->network; }
};

struct Tensor {
  std::shared_ptr<const flow::FlowRun> fields;
  const flow::PermeabilityTensor& k() const { return *fields->tensor; }
};

/// Strided view of member `field` of every element of `v` (no copy).
template <class S, class T>
py::array member(py::handle owner, const std::vector<S>& v, T S::*field) {
  return view(v.empty() ? nullptr : &(v[0].*field), v.size(), 0, sizeof(S), owner);
}
template <class S>
py::array member3(py::handle owner, const std::vector<S>& v, Vec3 S::*field) {
  return view(v.empty() ? nullptr : (v[0].*field).data(), v.size(), 3, sizeof(S), owner);
}
template <class T>
py::array vector_view(py::handle owner, const std::vector<T>& v, std::size_t cols = 0) {
  return view(v.data(), cols ? v.size() / cols : v.size(), cols, (cols ? cols : 1) * sizeof(T), owner);
}

py::dict by_face(const std::array<double, 6>& v) {
  py::dict d;
  for (int f = 0; f < 6; ++f) d[flow::kBoxFaceNames[f]] = v[f];
  return d;
}

py::dict report(const flow::SolveReport& r) {
  py::dict d;
  d["solver"] = r.solver;
  d["iterations"] = r.iterations;
  d["residual"] = r.residual;
  d["analyse_s"] = r.analyse_s;
  d["factorise_s"] = r.factorise_s;
  d["solve_s"] = r.solve_s;
  return d;
}

/// Flow velocity per element [m/s]: flux / b_h for triangles, flow rate / (b_h x pipe width) for pipes.
std::vector<double> velocity(const flow::Discretisation& d, std::vector<double> flux, std::span<const double> b) {
  const bool mesh = d.method == flow::Method::Mesh;
  const int k = mesh ? 3 : 1;
  for (std::size_t e = 0; e < d.elements(); ++e)
    for (int c = 0; c < k; ++c) flux[e * k + c] /= b[d.element_fracture[e]] * (mesh ? 1.0 : d.element_size[e]);
  return flux;
}

std::vector<double> checked_head(const FlowResults& f, const Eigen::Ref<const Eigen::VectorXd>& head) {
  if (std::size_t(head.size()) != f.disc().nodes())
    throw InputError(
        "", 0, "head",
        "expected one head per node (" + std::to_string(f.disc().nodes()) + "), got " + std::to_string(head.size()));
  return std::vector<double>(head.data(), head.data() + head.size());
}

py::array flux_of(const FlowResults& f, const std::vector<double>& head) {
  return copy(flow::element_flux(f.disc(), f.fields->transmissivity, head),
              f.disc().method == flow::Method::Mesh ? 3 : 0);
}

py::array velocity_of(const FlowResults& f, const std::vector<double>& head) {
  const flow::Discretisation& d = f.disc();
  return copy(velocity(d, flow::element_flux(d, f.fields->transmissivity, head), f.fields->apertures.hydraulic),
              d.method == flow::Method::Mesh ? 3 : 0);
}

/// Hydraulic aperture per network fracture from a number (every fracture) or an array-like of one value
/// per fracture [m]; each finite and >= 0.
std::vector<double> apertures_from(py::handle a, std::size_t fractures) {
  std::vector<double> b;
  if (py::isinstance<py::float_>(a) || py::isinstance<py::int_>(a)) b.assign(fractures, a.cast<double>());
  else {
    const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!arr || arr.ndim() != 1 || std::size_t(arr.shape(0)) != fractures)
      throw InputError(
          "", 0, "aperture",
          "expected a number or one hydraulic aperture [m] per network fracture (" + std::to_string(fractures) + ")");
    b.assign(arr.data(), arr.data() + arr.shape(0));
  }
  for (std::size_t i = 0; i < b.size(); ++i)
    if (!(b[i] >= 0) || !std::isfinite(b[i]))
      throw InputError("", 0, "aperture[" + std::to_string(i) + "]",
                       "expected a finite aperture >= 0 [m], got " + std::to_string(b[i]));
  return b;
}

double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

/// The face solve and (if `tensor`) the tensor solves of `m`'s network with hydraulic apertures `b`, on
/// the model's systems (built at the first call). Called without the GIL.
std::shared_ptr<const flow::FlowRun> resolve(FlowModel& m, std::vector<double> b, bool tensor) {
  const std::lock_guard<std::mutex> lock(m.mutex);
  const flow::FlowRun& g = *m.run;
  const flow::FlowSettings& s = m.settings;
  auto r = std::make_shared<flow::FlowRun>();
  Stopwatch w;
  const double cpu = cpu_seconds();
  r->apertures = {g.apertures.mechanical, std::move(b)};
  r->transmissivity = flow::element_transmissivity(g.disc, r->apertures.hydraulic, m.fluid());
  r->solver = g.solver;
  r->percolates = g.percolates;
  r->inactive_nodes = g.inactive_nodes;
  r->element_size = g.element_size;
  if (g.faces) {
    if (!m.faces)
      m.faces = std::make_unique<flow::FlowSystem>(g.disc, g.boundary.fixed,
                                                   flow::make_solver(g.solver, s.tolerance, s.max_iterations));
    // The clusters the stage switched off have every node fixed at head 0: their transmissivity enters
    // neither the free system nor a reaction.
    m.faces->set_transmissivity(r->transmissivity);
    r->faces = flow::solve_faces(*m.faces, g.boundary, g.percolates, r->face_inflow, r->warnings);
    r->unknowns = m.faces->unknowns();
    r->system_bytes = m.faces->memory_bytes();
  }
  if (tensor) {
    if (!m.tensor)
      m.tensor = std::make_unique<flow::FlowSystem>(g.disc, flow::tensor_boundary(g.disc, g.network).fixed,
                                                    flow::make_solver(g.solver, s.tolerance, s.max_iterations));
    m.tensor->set_transmissivity(r->transmissivity);
    r->tensor = flow::permeability_tensor(*m.tensor, g.disc, g.network, m.fluid());
  }
  r->solve_s = w.seconds();
  r->solve_cpu_s = cpu_seconds() - cpu;
  return r;
}

void warn(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(warning_type().ptr(), ("flow: " + w).c_str(), 1) != 0) throw py::error_already_set();
}

py::dict network_fractures(py::object self) {
  const auto& fr = self.cast<const FlowNetwork&>().net().fractures;
  using F = flow::NetworkFracture;
  py::dict d;
  d["source"] = member(self, fr, &F::source);
  d["patch"] = member(self, fr, &F::patch);
  d["joint_set"] = member(self, fr, &F::joint_set);
  d["cluster"] = member(self, fr, &F::cluster);
  d["faces"] = member(self, fr, &F::faces);
  d["area"] = member(self, fr, &F::area);
  d["radius"] = member(self, fr, &F::radius);
  d["normal"] = member3(self, fr, &F::normal);
  d["origin"] = member3(self, fr, &F::origin);
  d["u"] = member3(self, fr, &F::u);
  d["v"] = member3(self, fr, &F::v);
  py::list polygons;
  for (const F& f : fr)
    polygons.append(view(f.polygon.empty() ? nullptr : f.polygon[0].data(), f.polygon.size(), 3, sizeof(Vec3), self));
  d["polygon"] = polygons;
  return d;
}

py::dict network_traces(py::object self) {
  const auto& t = self.cast<const FlowNetwork&>().net().traces;
  using T = flow::Trace;
  py::dict d;
  d["a"] = member(self, t, &T::a);
  d["b"] = member(self, t, &T::b);
  d["face"] = member(self, t, &T::face);
  d["p"] = member3(self, t, &T::p);
  d["q"] = member3(self, t, &T::q);
  std::vector<double> length;
  for (const T& x : t) length.push_back(x.length());
  d["length"] = copy(length);
  return d;
}

const char* method_name(const flow::Discretisation& d) { return d.method == flow::Method::Mesh ? "mesh" : "graph"; }

/// The FlowResults of `run` (the stage's or talus.flow's) under settings `s`: a new model.
py::object make_results(std::shared_ptr<const flow::FlowRun> run, const flow::FlowSettings& s) {
  auto m = std::make_shared<FlowModel>();
  m->run = run;
  m->settings = s;
  return py::cast(FlowResults{std::move(m), std::move(run)});
}

void bind_network(py::module_& m) {
  py::class_<FlowNetwork>(m, "FlowNetwork", R"doc(
The fracture network of a flow run (flow::Network): every fracture as convex planar pieces clipped to the
domain box, the intersection and boundary traces, the connected clusters and what the builder removed.
Arrays are read-only views of the C++ storage (no copy) unless said otherwise. Face bits: bit f for
talus.BOX_FACES[f] ('x-', 'x+', 'y-', 'y+', 'z-', 'z+').)doc")
      .def(
          "__len__", [](const FlowNetwork& n) { return n.net().fractures.size(); }, "Number of network fractures.")
      .def_property_readonly("fractures", &network_fractures, R"doc(
The network fractures (pieces), arrays of length F (views): source (int32, id of the model fracture it
comes from, an index into Model.fractures), patch (int32, patch of a non-persistent joint-set plane, else
-1), joint_set (int32, -1: none), cluster (int32, index into `clusters`), faces (uint8, bits of the box
faces it has a boundary trace on), area [m^2], radius [m] (the disc's, else sqrt(area / pi)), normal,
origin [m], u, v (F, 3): the in-plane frame p = origin + x u + y v; polygon: list of (n, 3) [m],
counter-clockwise about the normal.)doc")
      .def_property_readonly("traces", &network_traces, R"doc(
The traces, arrays of length T: a, b (int32, network fractures; b = -1 for a boundary trace), face
(int32, box face of a boundary trace, else -1), p, q (T, 3) end points [m] (views); length (T,) [m] (copy).)doc")
      .def_property_readonly(
          "clusters",
          [](py::object self) {
            py::list l;
            for (const flow::Cluster& c : self.cast<const FlowNetwork&>().net().clusters)
              l.append(vector_view(self, c.fractures));
            return l;
          },
          "The connected clusters kept: a list of int32 arrays of network fracture indices, sorted (views).")
      .def_property_readonly(
          "cluster_faces",
          [](py::object self) {
            return member(self, self.cast<const FlowNetwork&>().net().clusters, &flow::Cluster::faces);
          },
          "Box-face bits each cluster touches (C,) uint8 (view).")
      .def_property_readonly(
          "counts",
          [](const FlowNetwork& n) {
            return to_python(app::flow_summary(*n.model->run, n.model->settings)["network"]);
          },
          R"doc(
What the builder did, as the summary's flow.network keys (docs/summary/flow.md): input_fractures, pieces,
fractures, intersections, boundary_traces, clusters, clusters_all, isolated_removed, dead_ends_removed,
short_traces, coplanar_removed, coplanar_ids, on_boundary, outside, tolerance [m].)doc")
      .def_property_readonly(
          "intersections", [](const FlowNetwork& n) { return n.net().intersections(); },
          "Number of fracture-fracture traces.")
      .def_property_readonly(
          "lo", [](const FlowNetwork& n) { return Vec3(n.net().lo); }, "Domain box minimum corner (3,) [m].")
      .def_property_readonly(
          "hi", [](const FlowNetwork& n) { return Vec3(n.net().hi); }, "Domain box maximum corner (3,) [m].")
      .def_property_readonly(
          "tolerance", [](const FlowNetwork& n) { return n.net().tolerance; }, "Absolute geometric tolerance [m].")
      .def("__repr__", [](const FlowNetwork& n) {
        return "<talus.FlowNetwork: " + std::to_string(n.net().fractures.size()) + " fractures, " +
            std::to_string(n.net().intersections()) + " intersections, " + std::to_string(n.net().clusters.size()) +
            " clusters>";
      });
}

void bind_tensor(py::module_& m) {
  py::class_<Tensor>(m, "PermeabilityTensor", R"doc(
The equivalent permeability tensor of the rock mass (flow::PermeabilityTensor) from three unit head
gradients -grad h = e_x, e_y, e_z applied as a linear head on every boundary node (docs/flow.md, "Flows,
balance, tensor"). 3x3 matrices are copies; `heads` are views.)doc")
      .def_property_readonly(
          "permeability", [](const Tensor& t) { return Mat3(t.k().permeability); },
          "k (3, 3) [m^2]: column j is the mean Darcy flux for -grad h = e_j, times mu / (rho g).")
      .def_property_readonly(
          "symmetric", [](const Tensor& t) { return Mat3(t.k().symmetric); }, "(k + k^T) / 2 (3, 3) [m^2].")
      .def_property_readonly(
          "conductivity", [](const Tensor& t) { return Mat3(t.k().conductivity); },
          "Hydraulic conductivity K = k rho g / mu (3, 3) [m/s].")
      .def_property_readonly(
          "asymmetry", [](const Tensor& t) { return t.k().asymmetry; }, "|k - k^T|_F / |k|_F [-].")
      .def_property_readonly(
          "principal", [](const Tensor& t) { return Vec3(t.k().principal); },
          "Eigenvalues of the symmetric part, largest first (3,) [m^2].")
      .def_property_readonly(
          "directions", [](const Tensor& t) { return Mat3(t.k().directions); },
          "Unit eigenvectors as columns, in the order of `principal` (3, 3) [-].")
      .def_property_readonly(
          "face_outflow",
          [](const Tensor& t) {
            std::vector<double> v;
            for (const auto& row : t.k().face_outflow) v.insert(v.end(), row.begin(), row.end());
            return copy(v, 6);
          },
          "Net outflow through each box face (columns in talus.BOX_FACES order) for each gradient (rows) (3, 6) "
          "[m^3/s]: the directional flows.")
      .def_property_readonly(
          "balance_error", [](const Tensor& t) { return t.k().balance_error; },
          "Largest imbalance of the three solves over the largest of their inflows [-].")
      .def_property_readonly(
          "unknowns", [](const Tensor& t) { return t.k().unknowns; }, "Free heads of the tensor system.")
      .def_property_readonly(
          "reports",
          [](const Tensor& t) {
            py::list l;
            for (const flow::SolveReport& r : t.k().reports) l.append(report(r));
            return l;
          },
          "Per gradient: solver, iterations, residual [-], analyse_s, factorise_s, solve_s [s].")
      .def_property_readonly(
          "heads",
          [](py::object self) {
            py::list l;
            for (const std::vector<double>& h : self.cast<const Tensor&>().k().heads) l.append(vector_view(self, h));
            return l;
          },
          "Head per node under each of the three gradients: a list of three (N,) arrays [m] (views).")
      .def("__repr__", [](const Tensor& t) {
        const Vec3& p = t.k().principal;
        return "<talus.PermeabilityTensor: principal " + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " +
            std::to_string(p[2]) + " m^2>";
      });
}

/// The face-solve field `get` of `f` as a view, or None without a face solve.
template <class Get>
py::object face_field(py::object self, Get get) {
  const FlowResults& f = self.cast<const FlowResults&>();
  if (!f.fields->faces) return py::none();
  return vector_view(self, get(*f.fields->faces));
}

void bind_results(py::module_& m) {
  py::class_<FlowResults>(m, "FlowResults", R"doc(
Steady flow through the fracture network of a case (flow::FlowRun): the network, the mesh or graph, the
face solve (with [[flow.boundary]]) and the permeability tensor (with tensor = true). From Run.flow after
the 'flow' stage, talus.flow(case) or FlowResults.resolve(...). Arrays are read-only views of the C++
storage (no copy) where the layout allows, copies where they are computed (said per attribute). N nodes,
M elements (triangles of the mesh or two-node pipes of the graph), F network fractures. Units SI; head
h = p / (rho g) + z.)doc")
      .def_property_readonly(
          "discretisation", [](const FlowResults& f) { return std::string(method_name(f.disc())); },
          "'mesh' (conforming triangulation) or 'graph' (pipes between trace midpoints).")
      .def_property_readonly(
          "network", [](const FlowResults& f) { return FlowNetwork{f.model}; },
          "The FlowNetwork (fractures, traces, clusters, counts).")
      .def_property_readonly(
          "nodes",
          [](py::object self) { return vector_view(self, self.cast<const FlowResults&>().disc().node_xyz, 3); },
          "Node positions (N, 3) [m] (view).")
      .def_property_readonly(
          "node_faces",
          [](py::object self) { return vector_view(self, self.cast<const FlowResults&>().disc().node_faces); },
          "Box-face bits of the faces each node lies on (N,) uint8 (view).")
      .def_property_readonly(
          "elements",
          [](py::object self) {
            const flow::Discretisation& d = self.cast<const FlowResults&>().disc();
            return vector_view(self, d.element_nodes, std::size_t(d.nodes_per_element));
          },
          "Node ids of each element (M, 3) for triangles, (M, 2) for pipes, int32 (view).")
      .def_property_readonly(
          "element_fracture",
          [](py::object self) { return vector_view(self, self.cast<const FlowResults&>().disc().element_fracture); },
          "Network fracture of each element (M,) int32 (view; index into network.fractures).")
      .def_property_readonly(
          "element_source",
          [](const FlowResults& f) {
            const flow::Discretisation& d = f.disc();
            std::vector<std::int32_t> s(d.elements());
            for (std::size_t e = 0; e < s.size(); ++e) s[e] = d.fracture_source[d.element_fracture[e]];
            return copy(s);
          },
          "Source fracture id of each element (M,) int32 (copy; results.h5 /flow/element/fracture).")
      .def_property_readonly(
          "element_size",
          [](py::object self) { return vector_view(self, self.cast<const FlowResults&>().disc().element_size); },
          "Triangle area [m^2] or pipe width [m] (M,) (view).")
      .def_property_readonly(
          "couplings",
          [](py::object self) {
            const flow::Discretisation& d = self.cast<const FlowResults&>().disc();
            py::dict c;
            c["i"] = vector_view(self, d.ci);
            c["j"] = vector_view(self, d.cj);
            c["element"] = vector_view(self, d.ce);
            c["g"] = vector_view(self, d.cg);
            return c;
          },
          R"doc(
The couplings of the system A = sum_c T_e g_c (e_i - e_j)(e_i - e_j)^T (views): i, j (nodes), element
(int32), g geometric factor [-] (cot of the opposite angle / 2, or pipe width / length).)doc")
      .def_property_readonly(
          "mesh_quality",
          [](const FlowResults& f) -> py::object {
            const flow::Discretisation& d = f.disc();
            if (d.method != flow::Method::Mesh) return py::none();
            py::dict q;
            q["element_size"] = f.geometry().element_size;
            q["min_angle_deg"] = d.min_angle_deg;
            q["min_angle_fracture"] = d.min_angle_fracture;
            q["steiner_nodes"] = d.steiner_nodes;
            q["degenerate_elements"] = d.degenerate_elements;
            return q;
          },
          "Mesh only (else None): element_size used [m], min_angle_deg [deg] and its network fracture, "
          "steiner_nodes, degenerate_elements.")
      .def_property_readonly(
          "fixed",
          [](const FlowResults& f) -> py::object {
            if (!f.fields->faces) return py::none();
            const std::vector<char>& x = f.geometry().boundary.fixed;
            py::array_t<bool> a(py::ssize_t(x.size()));
            for (std::size_t i = 0; i < x.size(); ++i) a.mutable_data()[i] = x[i] != 0;
            return a;
          },
          "Face solve: nodes of fixed head (N,) bool (copy), else None.")
      .def_property_readonly(
          "boundary_face",
          [](py::object self) -> py::object {
            const FlowResults& f = self.cast<const FlowResults&>();
            if (!f.fields->faces) return py::none();
            return vector_view(self, f.geometry().boundary.face);
          },
          "Face solve: the box face whose condition each node takes, -1 if free (N,) int32 (view), else None.")
      .def_property_readonly(
          "head",
          [](py::object self) {
            return face_field(
                self, [](const auto& h) -> auto& { return h.head; });
          },
          "Face solve: hydraulic head per node (N,) [m] (view), else None.")
      .def_property_readonly(
          "reaction",
          [](py::object self) {
            return face_field(
                self, [](const auto& h) -> auto& { return h.reaction; });
          },
          "Face solve: flow entering the network at each fixed node (N,) [m^3/s] (0 at free nodes; view).")
      .def_property_readonly(
          "coupling_flux",
          [](py::object self) {
            return face_field(
                self, [](const auto& h) -> auto& { return h.flux; });
          },
          "Face solve: flow from node i to node j of each coupling (C,) [m^3/s] (view).")
      .def_property_readonly(
          "pressure",
          [](const FlowResults& f) -> py::object {
            if (!f.fields->faces) return py::none();
            const flow::Discretisation& d = f.disc();
            std::vector<double> p = f.fields->faces->head;
            const double rho_g = f.model->fluid().rho_g();
            for (std::size_t i = 0; i < p.size(); ++i) p[i] = rho_g * (p[i] - d.node_xyz[3 * i + 2]);
            return copy(p);
          },
          "Face solve: fluid pressure p = rho g (h - z) per node (N,) [Pa] (copy), else None.")
      .def_property_readonly(
          "flux",
          [](const FlowResults& f) -> py::object {
            if (!f.fields->faces) return py::none();
            return flux_of(f, f.fields->faces->head);
          },
          "Face solve: Darcy flux per unit width -T grad h per triangle (M, 3) [m^2/s], or flow rate along "
          "each pipe from its first node (M,) [m^3/s] (copy), else None.")
      .def_property_readonly(
          "velocity",
          [](const FlowResults& f) -> py::object {
            if (!f.fields->faces) return py::none();
            return velocity_of(f, f.fields->faces->head);
          },
          "Face solve: mean flow velocity flux / b_h (M, 3), pipes flow rate / (b_h width) (M,) [m/s] (copy).")
      .def(
          "flux_for",
          [](const FlowResults& f, const Eigen::Ref<const Eigen::VectorXd>& head) {
            return flux_of(f, checked_head(f, head));
          },
          py::arg("head"), "Element flux (as `flux`) of any head field (N,) [m], e.g. tensor.heads[0] (copy).")
      .def(
          "velocity_for",
          [](const FlowResults& f, const Eigen::Ref<const Eigen::VectorXd>& head) {
            return velocity_of(f, checked_head(f, head));
          },
          py::arg("head"), "Element velocity (as `velocity`) of any head field (N,) [m] (copy).")
      .def_property_readonly(
          "hydraulic_aperture",
          [](py::object self) {
            return vector_view(self, self.cast<const FlowResults&>().fields->apertures.hydraulic);
          },
          "Hydraulic aperture b_h per network fracture (F,) [m] (view): the one the cubic law uses.")
      .def_property_readonly(
          "mechanical_aperture",
          [](py::object self) {
            return vector_view(self, self.cast<const FlowResults&>().fields->apertures.mechanical);
          },
          "Mechanical aperture per network fracture (F,) [m] (view).")
      .def_property_readonly(
          "aperture",
          [](const FlowResults& f) {
            const flow::Discretisation& d = f.disc();
            std::vector<double> b(d.elements());
            for (std::size_t e = 0; e < b.size(); ++e) b[e] = f.fields->apertures.hydraulic[d.element_fracture[e]];
            return copy(b);
          },
          "Hydraulic aperture per element (M,) [m] (copy; results.h5 /flow/element/aperture).")
      .def_property_readonly(
          "transmissivity",
          [](py::object self) { return vector_view(self, self.cast<const FlowResults&>().fields->transmissivity); },
          "T = rho g b_h^3 / (12 mu) per element (M,) [m^2/s] (view).")
      .def_property_readonly(
          "inflow",
          [](const FlowResults& f) -> py::object {
            return f.fields->faces ? py::cast(f.fields->faces->inflow) : py::none();
          },
          "Face solve: net flow in through the faces with a condition [m^3/s], else None.")
      .def_property_readonly(
          "outflow",
          [](const FlowResults& f) -> py::object {
            return f.fields->faces ? py::cast(f.fields->faces->outflow) : py::none();
          },
          "Face solve: net flow out [m^3/s], else None.")
      .def_property_readonly(
          "balance_error",
          [](const FlowResults& f) -> py::object {
            return f.fields->faces ? py::cast(f.fields->faces->balance_error) : py::none();
          },
          "Face solve: |inflow - outflow| / inflow [-], else None.")
      .def_property_readonly(
          "face_inflow",
          [](const FlowResults& f) -> py::object {
            return f.fields->faces ? py::object(by_face(f.fields->face_inflow)) : py::none();
          },
          "Face solve: net flow entering through each face, {'x-': Q, ...} [m^3/s], else None.")
      .def_property_readonly(
          "percolates", [](const FlowResults& f) { return f.fields->percolates; },
          "Face solve: some cluster joins two faces of different head (False: no flow, exactly).")
      .def_property_readonly(
          "inactive_nodes", [](const FlowResults& f) { return f.fields->inactive_nodes; },
          "Face solve: nodes of clusters touching no face with a condition (head 0, no flow).")
      .def_property_readonly(
          "unknowns", [](const FlowResults& f) { return f.fields->unknowns; }, "Free heads of the face solve.")
      .def_property_readonly(
          "memory_bytes", [](const FlowResults& f) { return f.fields->system_bytes; },
          "Matrix, coupling slots and vectors of the face system [bytes] (the factor not included).")
      .def_property_readonly(
          "solver",
          [](const FlowResults& f) {
            py::dict d = f.fields->faces ? report(f.fields->faces->report) : py::dict();
            d["solver"] = f.fields->solver;
            return d;
          },
          "The solver used ('cg' or 'cholmod', 'auto' resolved) and, with a face solve, its iterations, "
          "residual [-], analyse_s, factorise_s, solve_s [s].")
      .def_property_readonly(
          "tensor",
          [](const FlowResults& f) -> py::object { return f.fields->tensor ? py::cast(Tensor{f.fields}) : py::none(); },
          "The PermeabilityTensor (with tensor = true or resolve(tensor=True)), else None.")
      .def_property_readonly(
          "timing",
          [](const FlowResults& f) {
            const flow::FlowRun& r = *f.fields;
            py::dict d;
            d["network_s"] = r.network_s;
            d["discretise_s"] = r.discretise_s;
            d["solve_s"] = r.solve_s;
            d["network_cpu_s"] = r.network_cpu_s;
            d["discretise_cpu_s"] = r.discretise_cpu_s;
            d["solve_cpu_s"] = r.solve_cpu_s;
            return d;
          },
          "Wall and process CPU times of the parts [s] (a re-solve: network and discretise 0).")
      .def_property_readonly(
          "warnings", [](const FlowResults& f) { return f.fields->warnings; },
          "Warnings of this solution (also issued as talus.TalusWarning).")
      .def_property_readonly(
          "fluid",
          [](const FlowResults& f) {
            py::dict d;
            d["viscosity"] = f.model->settings.viscosity;
            d["density"] = f.model->settings.density;
            d["gravity"] = f.model->settings.gravity;
            return d;
          },
          "The fluid: viscosity mu [Pa s], density rho [kg/m^3], gravity g [m/s^2].")
      .def(
          "resolve",
          [](const FlowResults& f, py::handle aperture, std::optional<bool> tensor) {
            std::vector<double> b;
            try {
              b = apertures_from(aperture, f.geometry().network.fractures.size());
            } catch (const InputError& e) {
              raise_input_error(e, "resolve");
            }
            const bool with_tensor = tensor.value_or(f.fields->tensor.has_value());
            std::shared_ptr<const flow::FlowRun> r;
            {
              py::gil_scoped_release release;
              r = resolve(*f.model, std::move(b), with_tensor);
            }
            warn(r->warnings);
            return FlowResults{f.model, std::move(r)};
          },
          py::arg("aperture"), py::arg("tensor") = py::none(), R"doc(
Solves again with new hydraulic apertures on the same network, discretisation and boundary: `aperture`
is one value for every network fracture or an array (F,) [m] (per source fracture b_src:
b_src[network.fractures['source']]), each finite and >= 0. Returns a new FlowResults sharing this one's
network and mesh arrays; the mechanical apertures stay. tensor: also the tensor solves (default: as
this result). The systems are built at the first re-solve of a network and then only refilled and
refactorised (no network, mesh or symbolic analysis again; docs/python.md gives the cost). Raises
InputError for a bad aperture array, NumericalError when zero apertures leave heads unconnected to a
fixed face (naming the fractures). The GIL is released while solving.)doc")
      .def("__repr__", [](const FlowResults& f) {
        const flow::Discretisation& d = f.disc();
        std::string s = "<talus.FlowResults (" + std::string(method_name(d)) +
            "): " + std::to_string(f.geometry().network.fractures.size()) + " fractures, " + std::to_string(d.nodes()) +
            " nodes, " + std::to_string(d.elements()) + " elements";
        if (f.fields->faces) s += ", inflow " + std::to_string(f.fields->faces->inflow) + " m^3/s";
        if (f.fields->tensor) s += ", tensor";
        return s + ">";
      });
}

}  // namespace

py::object flow_results(std::shared_ptr<const flow::FlowRun> run, const flow::FlowSettings& settings) {
  return make_results(std::move(run), settings);
}

void bind_flow(py::module_& m) {
  py::tuple faces(6);
  for (int f = 0; f < 6; ++f) faces[f] = flow::kBoxFaceNames[f];
  m.attr("BOX_FACES") = faces;
  bind_network(m);
  bind_tensor(m);
  bind_results(m);
  m.def(
      "flow",
      [](const io::Case& c, const blocks::Model* model) {
        if (!c.flow.present) raise_input_error(InputError(c.file, 0, "flow", "talus.flow needs a [flow] section"), "");
        std::shared_ptr<const flow::FlowRun> r;
        try {
          py::gil_scoped_release release;
          const std::vector<blocks::Fracture> fractures =
              model ? model->fractures : blocks::generate_fractures(c.model, c.seed);
          r = std::make_shared<flow::FlowRun>(
              flow::run_flow(fractures, c.model.domain.min, c.model.domain.max, c.flow, c.seed));
        } catch (const InputError& e) {
          raise_input_error(e, c.file);
        }
        warn(r->warnings);
        return make_results(std::move(r), c.flow);
      },
      py::arg("case"), py::arg("model") = nullptr, R"doc(
Steady flow through the fractures of `case` ([flow] section, docs/cases/flow.md), without writing files:
those of `model` (a cut Model) when given, else those the case's joint sets, [[fracture]] tables and
[dfn] describe, drawn with the case seed (no blocks are cut). Returns FlowResults. [flow.study] is not
run (a study is a loop in Python: examples/python/dfn_seed_sweep.py). Raises InputError, NumericalError
(a singular system, a solver that fails); warnings as talus.TalusWarning. The GIL is released.)doc");
}

}  // namespace talus::python
