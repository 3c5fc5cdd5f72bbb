/// Stage "flow": steady Darcy flow through the fracture network of the case (flow::run_flow) on the
/// fractures of the cut model when an earlier stage cut one, otherwise on the fractures the case's joint
/// sets, [[fracture]] tables and [dfn] describe (no blocks needed). Writes results.h5 / results.xdmf
/// (flow.h5 / flow.xdmf when the cut stage wrote the block results), flow_network.png, and the `flow`
/// summary keys (docs/summary/flow.md). Wall time: timing.flow_s.
#include <algorithm>
#include <memory>

#include "app/stage.hpp"
#include "blocks/cutter.hpp"
#include "flow/flow.hpp"
#include "io/chart.hpp"
#include "io/csv.hpp"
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

/// Directional permeability along axis `a` from a face solve between its two faces: k = Q mu L / (rho g A dh).
double directional_k(const std::vector<blocks::Fracture>& fr, const io::Case& c, int axis) {
  flow::FlowSettings s = c.flow;
  s.tensor = false;
  s.boundary = {{flow::BoxFace(2 * axis), 1.0, std::nullopt}, {flow::BoxFace(2 * axis + 1), 0.0, std::nullopt}};
  const Vec3 lo = c.model.domain.min, hi = c.model.domain.max, e = hi - lo;
  const flow::FlowRun r = flow::run_flow(fr, lo, hi, s, c.seed);
  if (!r.percolates) return 0.0;
  return r.faces->inflow * s.viscosity * e[axis] / (s.density * s.gravity * (e.prod() / e[axis]));
}

/// [flow.study]: k against P32 over seeds; flow_study.csv, flow_study_k.png, flow_study_percolation.png.
void run_study(RunContext& ctx) {
  const io::Case& c = ctx.kase;
  const flow::StudySettings& st = c.flow.study;
  io::CsvTable t(
      {"p32", "seed", "discs", "percolates_x", "kx_m2", "ky_m2", "kz_m2", "k1_m2", "k2_m2", "k3_m2", "asymmetry"});
  std::vector<double> p32s, kmean, kmean_tensor, perc;
  ctx.progress.begin("flow study", double(st.p32.size() * std::size_t(st.seeds)));
  int done = 0;
  for (double p32 : st.p32) {
    double ksum = 0, ktsum = 0;
    int percolating = 0;
    for (int k = 0; k < st.seeds; ++k) {
      blocks::ModelSettings m = c.model;
      m.dfn[0].p32 = p32;
      const std::uint64_t seed = c.seed + std::uint64_t(k);
      const std::vector<blocks::Fracture> fr = blocks::generate_fractures(m, seed);
      double kd[3];
      for (int a = 0; a < 3; ++a) kd[a] = fr.empty() ? 0.0 : directional_k(fr, c, a);
      flow::FlowSettings s = c.flow;
      s.tensor = true;
      s.boundary.clear();
      Vec3 principal = Vec3::Zero();
      double asym = 0;
      if (!fr.empty()) {
        const flow::FlowRun r = flow::run_flow(fr, c.model.domain.min, c.model.domain.max, s, seed);
        principal = r.tensor->principal, asym = r.tensor->asymmetry;
      }
      t.add_row({p32, double(seed), double(fr.size()), kd[0] > 0 ? 1.0 : 0.0, kd[0], kd[1], kd[2], principal[0],
                 principal[1], principal[2], asym});
      percolating += kd[0] > 0;
      ksum += (kd[0] + kd[1] + kd[2]) / 3;
      ktsum += principal.sum() / 3;
      ctx.progress.update(++done);
    }
    p32s.push_back(p32);
    kmean.push_back(ksum / st.seeds);
    kmean_tensor.push_back(ktsum / st.seeds);
    perc.push_back(double(percolating) / st.seeds);
  }
  ctx.progress.end();
  t.write(ctx.out_dir / "flow_study.csv");
  io::Chart k;
  k.title = "DFN permeability (mean of the three directions) over " + std::to_string(st.seeds) + " seeds";
  k.x_label = "P32 [m^2/m^3]";
  k.y_label = "permeability [m^2]";
  k.log_y = true;
  std::vector<double> kd = kmean;
  for (double& x : kd) x = x > 0 ? x : std::nan("");  // log axis: no point where nothing percolates
  k.series.push_back({"face solves", p32s, kd, io::ChartSeries::Style::LinesPoints});
  k.series.push_back({"tensor", p32s, kmean_tensor, io::ChartSeries::Style::LinesPoints});
  if (auto w = io::write_chart_png(k, ctx.out_dir / "flow_study_k.png")) io::add_warning(ctx.summary, *w);
  io::Chart p;
  p.title = "percolation: share of seeds whose network connects x- to x+";
  p.x_label = "P32 [m^2/m^3]";
  p.y_label = "fraction percolating [-]";
  p.series.push_back({"x- to x+", p32s, perc, io::ChartSeries::Style::LinesPoints});
  if (auto w = io::write_chart_png(p, ctx.out_dir / "flow_study_percolation.png")) io::add_warning(ctx.summary, *w);
  json& f = ctx.summary["flow"]["study"];
  f["p32"] = p32s;
  f["k_mean"] = kmean;
  f["k_tensor_mean"] = kmean_tensor;
  f["percolating_fraction"] = perc;
  // Threshold: the smallest P32 at which at least half of the seeds percolate (null if none).
  json threshold = nullptr;
  for (std::size_t i = 0; i < perc.size(); ++i)
    if (perc[i] >= 0.5) {
      threshold = p32s[i];
      break;
    }
  f["percolation_p32"] = threshold;
  f["csv"] = "flow_study.csv";
}

}  // namespace

json flow_summary(const flow::FlowRun& r, const flow::FlowSettings& s) {
  json f;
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
    f["percolates"] = r.percolates;
    f["inactive_nodes"] = r.inactive_nodes;
    f["iterations"] = r.faces->report.iterations;
    f["residual"] = r.faces->report.residual;
    f["memory_bytes"] = r.system_bytes;
  }
  if (r.tensor) f["tensor"] = tensor_keys(*r.tensor);
  f["timing"] = {
      {"network_s", r.network_s},         {"discretise_s", r.discretise_s},         {"solve_s", r.solve_s},
      {"network_cpu_s", r.network_cpu_s}, {"discretise_cpu_s", r.discretise_cpu_s}, {"solve_cpu_s", r.solve_cpu_s}};
  return f;
}

void run_flow(RunContext& ctx) {
  const io::Case& c = ctx.kase;
  const flow::FlowSettings& s = c.flow;
  if (!s.present) throw InputError(c.file, 0, "flow", "stage 'flow' needs a [flow] section");
  if (s.study.present) return run_study(ctx);
  ctx.progress.begin("flow", 0);
  const std::vector<blocks::Fracture> fractures =
      ctx.model ? ctx.model->fractures : blocks::generate_fractures(c.model, c.seed);
  auto r =
      std::make_shared<flow::FlowRun>(flow::run_flow(fractures, c.model.domain.min, c.model.domain.max, s, c.seed));
  ctx.progress.end();
  const flow::Fluid fluid{s.viscosity, s.density, s.gravity};

  json& f = ctx.summary["flow"];
  f = flow_summary(*r, s);
  for (const std::string& w : r->warnings) io::add_warning(ctx.summary, "flow: " + w);

  const std::string stem = ctx.results ? "flow" : "results";
  Stopwatch write;
  io::write_flow_results(ctx.out_dir, stem, *r, fluid, c.name);
  f["results"] = stem + ".xdmf";
  if (auto w = io::write_network_png(*r, ctx.out_dir / "flow_network.png")) io::add_warning(ctx.summary, *w);
  ctx.times.add("flow_write", write.seconds());
  ctx.flow = std::move(r);
}

}  // namespace talus::app
