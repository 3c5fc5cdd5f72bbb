/// Stage "flow": steady Darcy flow through the fracture network of the case (flow::run_flow) on the
/// fractures of the cut model when an earlier stage cut one, otherwise on the fractures the case's joint
/// sets, [[fracture]] tables and [dfn] describe (no blocks needed). Writes results.h5 / results.xdmf
/// (flow.h5 / flow.xdmf when the cut stage wrote the block results), flow_network.png, and the `flow`
/// summary keys (docs/summary/flow.md). Wall time: timing.flow_s.
#include <algorithm>

#include "app/stage.hpp"
#include "blocks/cutter.hpp"
#include "flow/flow.hpp"
#include "io/flow_output.hpp"
#include "io/summary.hpp"

namespace talus::app {

namespace {

using nlohmann::json;

json matrix(const Mat3& m) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return a;
}

json by_face(const std::array<double, 6>& v) {
  json o = json::object();
  for (int f = 0; f < 6; ++f) o[flow::kBoxFaceNames[f]] = v[f];
  return o;
}

json network_keys(const flow::Network& n) {
  const flow::NetworkStats& s = n.stats;
  json j;
  j["input_fractures"] = s.input_fractures;
  j["pieces"] = s.pieces;
  j["fractures"] = n.fractures.size();
  j["intersections"] = n.intersections();
  j["boundary_traces"] = int(n.traces.size()) - n.intersections();
  j["clusters"] = n.clusters.size();
  j["clusters_all"] = s.clusters_all;
  j["isolated_removed"] = s.isolated_removed;
  j["dead_ends_removed"] = s.dead_ends_removed;
  j["short_traces"] = s.short_traces;
  j["coplanar_removed"] = s.coplanar_removed;
  j["coplanar_ids"] = s.coplanar_ids;
  j["on_boundary"] = s.on_boundary;
  j["outside"] = s.outside;
  j["tolerance"] = n.tolerance;
  return j;
}

json tensor_keys(const flow::PermeabilityTensor& k) {
  json j;
  j["permeability"] = matrix(k.permeability);
  j["symmetric"] = matrix(k.symmetric);
  j["conductivity"] = matrix(k.conductivity);
  j["asymmetry"] = k.asymmetry;
  j["principal"] = {k.principal[0], k.principal[1], k.principal[2]};
  j["directions"] = matrix(k.directions);  // columns
  json flows = json::array();
  for (int g = 0; g < 3; ++g) flows.push_back(by_face(k.face_outflow[g]));
  j["face_outflow"] = flows;
  j["balance_error"] = k.balance_error;
  j["unknowns"] = k.unknowns;
  json it = json::array(), res = json::array();
  for (const flow::SolveReport& r : k.reports) it.push_back(r.iterations), res.push_back(r.residual);
  j["iterations"] = it;
  j["residual"] = res;
  return j;
}

}  // namespace

void run_flow(RunContext& ctx) {
  const io::Case& c = ctx.kase;
  const flow::FlowSettings& s = c.flow;
  if (!s.present) throw InputError(c.file, 0, "flow", "stage 'flow' needs a [flow] section");
  ctx.progress.begin("flow", 0);
  const std::vector<blocks::Fracture> fractures =
      ctx.model ? ctx.model->fractures : blocks::generate_fractures(c.model, c.seed);
  flow::FlowRun r = flow::run_flow(fractures, c.model.domain.min, c.model.domain.max, s, c.seed);
  ctx.progress.end();
  const flow::Fluid fluid{s.viscosity, s.density, s.gravity};

  json& f = ctx.summary["flow"];
  f["discretisation"] = s.discretisation;
  f["solver"] = r.solver;
  f["network"] = network_keys(r.network);
  f["nodes"] = r.disc.nodes();
  f["elements"] = r.disc.elements();
  f["couplings"] = r.disc.couplings();
  if (r.disc.method == flow::Method::Mesh) {
    f["element_size"] = r.element_size;
    f["mesh"] = {{"min_angle_deg", r.disc.min_angle_deg},
                 {"steiner_nodes", r.disc.steiner_nodes},
                 {"degenerate_elements", r.disc.degenerate_elements}};
  }
  const std::vector<double>& b = r.apertures.hydraulic;
  if (!b.empty()) {
    double sum = 0;
    for (double x : b) sum += x;
    f["aperture"] = {{"model", s.aperture.model},
                     {"hydraulic", s.aperture.hydraulic},
                     {"min", *std::min_element(b.begin(), b.end())},
                     {"max", *std::max_element(b.begin(), b.end())},
                     {"mean", sum / double(b.size())}};
  }
  if (r.faces) {
    f["unknowns"] = r.unknowns;
    f["inflow"] = r.faces->inflow;
    f["outflow"] = r.faces->outflow;
    f["balance_error"] = r.faces->balance_error;
    f["face_inflow"] = by_face(r.face_inflow);
    f["percolates"] = r.faces->inflow > 0;
    f["inactive_nodes"] = r.inactive_nodes;
    f["iterations"] = r.faces->report.iterations;
    f["residual"] = r.faces->report.residual;
    f["memory_bytes"] = r.system_bytes;
  }
  if (r.tensor) f["tensor"] = tensor_keys(*r.tensor);
  f["timing"] = {{"network_s", r.network_s}, {"discretise_s", r.discretise_s}, {"solve_s", r.solve_s}};
  for (const std::string& w : r.warnings) io::add_warning(ctx.summary, "flow: " + w);

  const std::string stem = ctx.results ? "flow" : "results";
  Stopwatch write;
  io::write_flow_results(ctx.out_dir, stem, r, fluid, c.name);
  f["results"] = stem + ".xdmf";
  if (auto w = io::write_network_png(r, ctx.out_dir / "flow_network.png")) io::add_warning(ctx.summary, *w);
  ctx.times.add("flow_write", write.seconds());
}

}  // namespace talus::app
