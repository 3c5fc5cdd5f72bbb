#include "flow/flow.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <ctime>

#include "core/error.hpp"
#include "core/timer.hpp"

namespace talus::flow {

namespace {

double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

/// The mass balance measures how well the fixed-node reactions, differences of heads, resolve the flow.
/// With a strong transmissivity contrast the head drop across the strong fractures falls below the
/// round-off of the heads (T ratio 1e9: 1e-5 of the flow; 1e12: 2 %): above 1e-7 a warning, above 1e-3
/// a NumericalError, since the inflow is then wrong by more than 0.1 %.
void check_balance(double error, const std::string& solver, const std::string& what,
                   std::vector<std::string>* warnings) {
  const std::string msg = "mass balance error " + std::to_string(error) + " in " + what + " (solver " + solver +
      "): the head drop across the most conductive fractures is below the round-off of the "
      "heads (aperture contrast)";
  if (error > 1e-3) throw NumericalError(msg + "; the inflow cannot be trusted");
  if (error > 1e-7 && warnings) warnings->push_back(msg);
}

}  // namespace

std::vector<double> element_transmissivity(const Discretisation& d, std::span<const double> aperture,
                                           const Fluid& fluid) {
  std::vector<double> t(d.elements());
  for (std::size_t e = 0; e < t.size(); ++e) t[e] = transmissivity(aperture[d.element_fracture[e]], fluid);
  return t;
}

std::vector<double> element_transmissivity(std::span<const double> aperture_per_element, const Fluid& fluid) {
  std::vector<double> t(aperture_per_element.size());
  for (std::size_t e = 0; e < t.size(); ++e) t[e] = transmissivity(aperture_per_element[e], fluid);
  return t;
}

TensorSolver::TensorSolver(const Discretisation& d, const Network& net, const std::string& solver, double tolerance,
                           int max_iterations)
    : d_(d), net_(net), sys_(d, tensor_boundary(d, net).fixed, make_solver(solver, tolerance, max_iterations)) {}

PermeabilityTensor TensorSolver::solve(std::span<const double> t, const Fluid& fluid) {
  sys_.set_transmissivity(t);
  return permeability_tensor(sys_, d_, net_, fluid);
}

PermeabilityTensor permeability_tensor(const Discretisation& d, std::span<const double> t, const Network& net,
                                       const Fluid& fluid, const std::string& solver, double tolerance,
                                       int max_iterations) {
  FlowSystem sys(d, tensor_boundary(d, net).fixed, make_solver(solver, tolerance, max_iterations));
  sys.set_transmissivity(t);
  return permeability_tensor(sys, d, net, fluid);
}

Boundary tensor_boundary(const Discretisation& d, const Network& net) {
  return linear_boundary(d, Vec3::UnitX(), 0.5 * (net.lo + net.hi));
}

PermeabilityTensor permeability_tensor(FlowSystem& sys, const Discretisation& d, const Network& net,
                                       const Fluid& fluid) {
  PermeabilityTensor k;
  const Vec3 centre = 0.5 * (net.lo + net.hi);
  const double volume = (net.hi - net.lo).prod();
  double imbalance[3] = {0, 0, 0}, largest_inflow = 0;
  for (int g = 0; g < 3; ++g) {
    // -grad h = e_g: head falls along axis g.
    const Boundary b = linear_boundary(d, Vec3::Unit(g), centre);
    const HeadSolution s = sys.solve(b.head);
    Vec3 moment = Vec3::Zero();
    for (std::size_t i = 0; i < d.nodes(); ++i) {
      if (!b.fixed[i]) continue;
      moment -= (d.node(i) - centre) * s.reaction[i];
      k.face_outflow[g][b.face[i]] -= s.reaction[i];
    }
    k.conductivity.col(g) = moment / volume;
    // The imbalance of each gradient relative to the largest inflow of the three: a direction with
    // (next to) no flow, e.g. across a single set, has an imbalance of round-off over round-off.
    imbalance[g] = s.balance_error * s.inflow;
    largest_inflow = std::max(largest_inflow, s.inflow);
    k.reports[g] = s.report;
    k.heads[g] = s.head;
  }
  k.unknowns = sys.unknowns();
  for (double x : imbalance) k.balance_error = std::max(k.balance_error, largest_inflow > 0 ? x / largest_inflow : 0.0);
  check_balance(k.balance_error, sys.solver().name(), "the tensor solves", nullptr);
  k.permeability = k.conductivity * (fluid.viscosity / fluid.rho_g());
  k.symmetric = 0.5 * (k.permeability + k.permeability.transpose());
  const double norm = k.permeability.norm();
  k.asymmetry = norm > 0 ? (k.permeability - k.permeability.transpose()).norm() / norm : 0.0;
  Eigen::SelfAdjointEigenSolver<Mat3> es(k.symmetric);
  for (int c = 0; c < 3; ++c) {
    k.principal[c] = es.eigenvalues()[2 - c];
    k.directions.col(c) = es.eigenvectors().col(2 - c);
  }
  return k;
}

std::vector<double> element_flux(const Discretisation& d, std::span<const double> t, std::span<const double> head) {
  std::vector<double> out;
  if (d.method == Method::Graph) {
    out.resize(d.elements());
    for (std::size_t c = 0; c < d.couplings(); ++c)
      out[d.ce[c]] = t[d.ce[c]] * d.cg[c] * (head[d.ci[c]] - head[d.cj[c]]);
    return out;
  }
  out.assign(3 * d.elements(), 0.0);
  for (std::size_t e = 0; e < d.elements(); ++e) {
    const int* n = &d.element_nodes[3 * e];
    const Vec3 x[3] = {d.node(n[0]), d.node(n[1]), d.node(n[2])};
    const Vec3 normal = (x[1] - x[0]).cross(x[2] - x[0]);
    const double area2 = normal.norm();
    if (!(area2 > 0)) continue;
    Vec3 grad = Vec3::Zero();
    for (int k = 0; k < 3; ++k) grad += head[n[k]] * (normal / area2).cross(x[(k + 2) % 3] - x[(k + 1) % 3]) / area2;
    const Vec3 q = -t[e] * grad;
    for (int c = 0; c < 3; ++c) out[3 * e + c] = q[c];
  }
  return out;
}

HeadSolution solve_faces(FlowSystem& sys, const Boundary& b, bool percolates, std::array<double, 6>& face_inflow,
                         std::vector<std::string>& warnings) {
  HeadSolution h = sys.solve(b.head);
  face_inflow.fill(0.0);
  if (percolates) {
    for (std::size_t i = 0; i < b.face.size(); ++i)
      if (b.face[i] >= 0) face_inflow[b.face[i]] += h.reaction[i];
  } else {  // no path between different heads: the exact answer is no flow
    std::fill(h.flux.begin(), h.flux.end(), 0.0);
    std::fill(h.reaction.begin(), h.reaction.end(), 0.0);
  }
  // Inflow, outflow and balance from the net flow through each face (local re-entry at a face nets out).
  double in = 0, out = 0, net = 0;
  for (double q : face_inflow) {
    if (q > 0) in += q;
    else out -= q;
    net += q;
  }
  h.inflow = in, h.outflow = out;
  h.balance_error = in > 0 ? std::abs(net) / in : 0.0;
  check_balance(h.balance_error, sys.solver().name(), "the face solve", &warnings);
  return h;
}

std::uint8_t condition_faces(const FlowSettings& s) {
  std::uint8_t bits = s.tensor ? 0x3F : 0;
  for (const FaceCondition& f : s.boundary) bits |= std::uint8_t(1u << int(f.face));
  return bits;
}

namespace {

/// Elements of clusters that touch none of `faces` carry no flow in a solve with conditions on `faces`:
/// their transmissivity is set to 0 and their nodes (and nodes of no element) are fixed at head 0, so
/// they neither float nor count in the balance. Returns the number of such nodes.
long deactivate(const Discretisation& d, const Network& net, std::uint8_t faces, Boundary& b, std::vector<double>& t) {
  std::vector<char> active(d.nodes(), 0);
  for (std::size_t e = 0; e < d.elements(); ++e) {
    const int c = net.fractures[d.element_fracture[e]].cluster;
    if (!(net.clusters[c].faces & faces)) {
      t[e] = 0.0;
      continue;
    }
    for (int k = 0; k < d.nodes_per_element; ++k) active[d.element_nodes[e * d.nodes_per_element + k]] = 1;
  }
  long n = 0;
  for (std::size_t i = 0; i < d.nodes(); ++i)
    if (!active[i] && !b.fixed[i]) b.fixed[i] = 1, b.head[i] = 0.0, ++n;
  return n;
}

/// Does some cluster touch two faces whose heads differ? Face heads: the value, or for a pressure the
/// range of p / (rho g) + z over the face (a pressure face alone can drive flow through its own cluster).
bool network_percolates(const Network& net, const FlowSettings& s) {
  for (const Cluster& c : net.clusters) {
    std::vector<double> heads;
    for (const FaceCondition& f : s.boundary)
      if (c.faces >> int(f.face) & 1) {
        if (f.pressure) return true;  // a head varying with z along the face
        heads.push_back(*f.head);
      }
    for (double h : heads)
      if (h != heads.front()) return true;
  }
  return false;
}

}  // namespace

FaceSolver::FaceSolver(const Discretisation& d, const Network& net, const FlowSettings& s, const std::string& solver)
    : boundary_(face_boundary(d, s.boundary, s.density * s.gravity)), percolates_(network_percolates(net, s)) {
  std::uint8_t bc = 0;
  for (const FaceCondition& f : s.boundary) bc |= std::uint8_t(1u << int(f.face));
  std::vector<double> ones(d.elements(), 1.0);
  inactive_nodes_ = deactivate(d, net, bc, boundary_, ones);
  inactive_.resize(d.elements());
  for (std::size_t e = 0; e < ones.size(); ++e) inactive_[e] = ones[e] == 0.0;
  sys_.emplace(d, boundary_.fixed, make_solver(solver, s.tolerance, s.max_iterations));
  no_flow_warning_ = "no flow: no cluster of the network connects faces of different head (" +
      std::to_string(net.clusters.size()) + " clusters kept); flow.percolates = false";
}

FaceSolver::Result FaceSolver::solve(std::span<const double> t, std::vector<std::string>* warnings) {
  std::vector<double> active(t.begin(), t.end());
  for (std::size_t e = 0; e < active.size(); ++e)
    if (inactive_[e]) active[e] = 0.0;
  sys_->set_transmissivity(active);
  Result r;
  std::vector<std::string> local;
  std::vector<std::string>& w = warnings ? *warnings : local;
  r.solution = solve_faces(*sys_, boundary_, percolates_, r.face_inflow, w);
  if (!percolates_) w.push_back(no_flow_warning_);
  return r;
}

FlowGeometry build_flow_geometry(const std::vector<blocks::Fracture>& fractures, const Vec3& lo, const Vec3& hi,
                                 const FlowSettings& s, std::uint64_t seed) {
  FlowGeometry g;
  const std::uint8_t faces = condition_faces(s);
  if (!faces) throw InputError("flow needs [[flow.boundary]] conditions on at least two faces, or tensor = true");
  {
    Stopwatch w;
    const double c = cpu_seconds();
    g.network = build_network(fractures, lo, hi, s.network, faces);
    g.apertures = assign_apertures(g.network, fractures, s.aperture, seed);
    g.network_s = w.seconds();
    g.network_cpu_s = cpu_seconds() - c;
  }
  {
    Stopwatch w;
    const double c = cpu_seconds();
    g.element_size = s.element_size > 0 ? s.element_size : (hi - lo).norm() / 50;
    const GraphEdges edges = s.graph_edges == "complete" ? GraphEdges::Complete : GraphEdges::Delaunay;
    g.disc = s.discretisation == "graph" ? build_graph(g.network, faces, edges) : build_mesh(g.network, g.element_size);
    g.discretise_s = w.seconds();
    g.discretise_cpu_s = cpu_seconds() - c;
  }
  if (g.disc.steiner_nodes > 0)
    g.warnings.push_back(std::to_string(g.disc.steiner_nodes) +
                         " mesh nodes were added where traces cross at points the trace split did not find; head "
                         "continuity there holds only on one fracture");
  // Unknowns of the face solve or of the tensor solve (all boundary nodes fixed): the larger decides.
  long free_nodes = 0;
  for (std::uint8_t b : g.disc.node_faces) free_nodes += (b & faces) == 0;
  g.solver = s.solver == "auto" ? auto_solver(g.disc.method == Method::Mesh, free_nodes) : s.solver;
  // Slivers slow CG (not CHOLMOD): a warning when CG is to solve them; the angle is in the summary anyway.
  if (g.solver == "cg" && g.disc.method == Method::Mesh && g.disc.elements() > 0 && g.disc.min_angle_deg < 1.0)
    g.warnings.push_back(
        "the mesh has triangles with angles down to " + std::to_string(g.disc.min_angle_deg) +
        " deg (network fracture " + std::to_string(g.disc.min_angle_fracture) + ", source fracture " +
        std::to_string(g.network.fractures[g.disc.min_angle_fracture].source) +
        "): traces at grazing angles; CG may need many iterations (solver = \"cholmod\" is not affected)");
  return g;
}

FlowRun run_flow(const std::vector<blocks::Fracture>& fractures, const Vec3& lo, const Vec3& hi, const FlowSettings& s,
                 std::uint64_t seed) {
  FlowRun r;
  const Fluid fluid{s.viscosity, s.density, s.gravity};
  FlowGeometry g = build_flow_geometry(fractures, lo, hi, s, seed);
  r.network = std::move(g.network);
  r.apertures = std::move(g.apertures);
  r.disc = std::move(g.disc);
  r.solver = std::move(g.solver);
  r.element_size = g.element_size;
  r.network_s = g.network_s, r.network_cpu_s = g.network_cpu_s;
  r.discretise_s = g.discretise_s, r.discretise_cpu_s = g.discretise_cpu_s;
  r.warnings = std::move(g.warnings);
  {
    Stopwatch w;
    const double c = cpu_seconds();
    r.transmissivity = element_transmissivity(r.disc, r.apertures.hydraulic, fluid);
    r.discretise_s += w.seconds();
    r.discretise_cpu_s += cpu_seconds() - c;
  }
  Stopwatch w;
  const double solve_cpu = cpu_seconds();
  if (!s.boundary.empty()) {
    FaceSolver faces(r.disc, r.network, s, r.solver);
    FaceSolver::Result f = faces.solve(r.transmissivity, &r.warnings);
    r.boundary = faces.boundary();
    r.inactive_nodes = faces.inactive_nodes();
    r.percolates = faces.percolates();
    r.faces = std::move(f.solution);
    r.face_inflow = f.face_inflow;
    r.unknowns = faces.system().unknowns();
    r.system_bytes = faces.system().memory_bytes();
  }
  if (s.tensor)
    r.tensor = permeability_tensor(r.disc, r.transmissivity, r.network, fluid, r.solver, s.tolerance, s.max_iterations);
  r.solve_s = w.seconds();
  r.solve_cpu_s = cpu_seconds() - solve_cpu;
  return r;
}

}  // namespace talus::flow
