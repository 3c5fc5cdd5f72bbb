#include "flow/flow.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <ctime>

#include "core/error.hpp"
#include "core/timer.hpp"

namespace talus::flow {

namespace {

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
bool percolates(const Network& net, const FlowSettings& s) {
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

FlowRun run_flow(const std::vector<blocks::Fracture>& fractures, const Vec3& lo, const Vec3& hi, const FlowSettings& s,
                 std::uint64_t seed) {
  FlowRun r;
  const std::uint8_t faces = condition_faces(s);
  if (!faces) throw InputError("flow needs [[flow.boundary]] conditions on at least two faces, or tensor = true");
  const Fluid fluid{s.viscosity, s.density, s.gravity};
  auto cpu = [] { return double(std::clock()) / CLOCKS_PER_SEC; };
  {
    Stopwatch w;
    const double c = cpu();
    r.network = build_network(fractures, lo, hi, s.network, faces);
    r.apertures = assign_apertures(r.network, fractures, s.aperture, seed);
    r.network_s = w.seconds();
    r.network_cpu_s = cpu() - c;
  }
  {
    Stopwatch w;
    const double c = cpu();
    r.element_size = s.element_size > 0 ? s.element_size : (hi - lo).norm() / 50;
    const GraphEdges edges = s.graph_edges == "complete" ? GraphEdges::Complete : GraphEdges::Delaunay;
    r.disc = s.discretisation == "graph" ? build_graph(r.network, faces, edges) : build_mesh(r.network, r.element_size);
    r.transmissivity = element_transmissivity(r.disc, r.apertures.hydraulic, fluid);
    r.discretise_s = w.seconds();
    r.discretise_cpu_s = cpu() - c;
  }
  if (r.disc.steiner_nodes > 0)
    r.warnings.push_back(std::to_string(r.disc.steiner_nodes) +
                         " mesh nodes were added where traces cross at points the trace split did not find; head "
                         "continuity there holds only on one fracture");
  Stopwatch w;
  const double solve_cpu = cpu();
  // Unknowns of the face solve or of the tensor solve (all boundary nodes fixed): the larger decides.
  long free_nodes = 0;
  for (std::uint8_t b : r.disc.node_faces) free_nodes += (b & faces) == 0;
  r.solver = s.solver == "auto" ? auto_solver(r.disc.method == Method::Mesh, free_nodes) : s.solver;
  // Slivers slow CG (not CHOLMOD): a warning when CG is to solve them; the angle is in the summary anyway.
  if (r.solver == "cg" && r.disc.method == Method::Mesh && r.disc.elements() > 0 && r.disc.min_angle_deg < 1.0)
    r.warnings.push_back(
        "the mesh has triangles with angles down to " + std::to_string(r.disc.min_angle_deg) +
        " deg (network fracture " + std::to_string(r.disc.min_angle_fracture) + ", source fracture " +
        std::to_string(r.network.fractures[r.disc.min_angle_fracture].source) +
        "): traces at grazing angles; CG may need many iterations (solver = \"cholmod\" is not affected)");
  if (!s.boundary.empty()) {
    r.boundary = face_boundary(r.disc, s.boundary, fluid.rho_g());
    std::vector<double> t = r.transmissivity;
    std::uint8_t bc = 0;
    for (const FaceCondition& f : s.boundary) bc |= std::uint8_t(1u << int(f.face));
    r.inactive_nodes = deactivate(r.disc, r.network, bc, r.boundary, t);
    FlowSystem sys(r.disc, r.boundary.fixed, make_solver(r.solver, s.tolerance, s.max_iterations));
    sys.set_transmissivity(t);
    r.percolates = percolates(r.network, s);
    r.faces = solve_faces(sys, r.boundary, r.percolates, r.face_inflow, r.warnings);
    r.unknowns = sys.unknowns();
    r.system_bytes = sys.memory_bytes();
    if (!r.percolates)
      r.warnings.push_back("no flow: no cluster of the network connects faces of different head (" +
                           std::to_string(r.network.clusters.size()) + " clusters kept); flow.percolates = false");
  }
  if (s.tensor)
    r.tensor = permeability_tensor(r.disc, r.transmissivity, r.network, fluid, r.solver, s.tolerance, s.max_iterations);
  r.solve_s = w.seconds();
  r.solve_cpu_s = cpu() - solve_cpu;
  return r;
}

}  // namespace talus::flow
