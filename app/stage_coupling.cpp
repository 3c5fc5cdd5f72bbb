/// The coupled flow run of the "flow" stage ([flow.coupling], docs/flow.md, "Coupling"): the network, its
/// discretisation, the face map and the two linear systems are built once; at every boundary stress state the
/// blocks are relaxed, the apertures are read from their joints, and the permeability tensor is solved again on
/// the same systems. Two-way coupling iterates relaxation and face solve to an aperture tolerance. Writes the
/// `flow.coupling` summary keys (docs/summary/flow.md), flow_coupling.csv, the k charts, the fields of every
/// state (flow.h5, flow_state_NNN.h5, flow.xdmf), a block snapshot per state in results.h5, and a checkpoint
/// after every state, from which `--restart` continues with the next.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <optional>

#include "app/coupling.hpp"
#include "app/flow_keys.hpp"
#include "app/stage.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "flow/block_faces.hpp"
#include "flow/coupling.hpp"
#include "io/chart.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/flow_output.hpp"
#include "io/summary.hpp"

namespace talus::app {

namespace {

using nlohmann::json;

double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

/// Wall and process CPU time of the three parts of a stress state [s].
struct Parts {
  double relax_s = 0, update_s = 0, solve_s = 0;
  double relax_cpu_s = 0, update_cpu_s = 0, solve_cpu_s = 0;
};

/// Adds the wall and CPU time of its scope to (wall, cpu).
class PartTimer {
 public:
  PartTimer(double& wall, double& cpu) : wall_(wall), cpu_(cpu), cpu0_(cpu_seconds()) {}
  ~PartTimer() { wall_ += clock_.seconds(), cpu_ += cpu_seconds() - cpu0_; }
  PartTimer(const PartTimer&) = delete;
  PartTimer& operator=(const PartTimer&) = delete;

 private:
  double &wall_, &cpu_;
  Stopwatch clock_;
  double cpu0_;
};

/// What the run builds once: the flow geometry, the face map and the two systems (pattern and symbolic analysis).
struct Coupled {
  Coupled(const io::Case& c, const blocks::Model& model)
      : kase(c),
        settings(tensor_settings(c.flow)),
        fluid{c.flow.viscosity, c.flow.density, c.flow.gravity},
        geometry(flow::build_flow_geometry(model.fractures, c.model.domain.min, c.model.domain.max, settings, c.seed)),
        map(flow::build_face_map(model, geometry.network, geometry.disc)),
        tensor(geometry.disc, geometry.network, geometry.solver, settings.tolerance, settings.max_iterations),
        joints(model, map, c) {
    if (!settings.boundary.empty()) faces.emplace(geometry.disc, geometry.network, settings, geometry.solver);
  }
  static flow::FlowSettings tensor_settings(flow::FlowSettings s) {
    s.tensor = true;
    return s;
  }
  const io::Case& kase;
  flow::FlowSettings settings;
  flow::Fluid fluid;
  flow::FlowGeometry geometry;
  flow::FaceMap map;
  flow::TensorSolver tensor;
  std::optional<flow::FaceSolver> faces;
  JointStates joints;
};

/// One stress state solved.
struct StateResult {
  std::vector<flow::PairState> pairs;
  flow::ElementApertures apertures;
  std::vector<double> transmissivity;
  flow::PermeabilityTensor tensor;
  std::optional<flow::FaceSolver::Result> face;
  int iterations = 0;        ///< relaxation + face solve rounds (two-way); 1 otherwise
  double change = 0.0;       ///< two-way: the last largest relative aperture change
  std::int64_t steps = 0;    ///< relaxation steps
  engine::RunReport report;  ///< of the last relaxation (its dt and critical step go into the checkpoint)
  bool interrupted = false;
  Parts parts;
};

std::string state_name(std::size_t index, const flow::StressState* s) {
  std::string n = "stress state " + std::to_string(index);
  if (!s) return n + " (the mechanics stage's)";
  char buf[160];
  std::snprintf(buf, sizeof buf, " (%s, sigma = %g, %g, %g Pa)", s->kind.c_str(), s->stress.x(), s->stress.y(),
                s->stress.z());
  return n + buf;
}

/// Relaxes `world` under `loads` with the case's [mechanics] settings (always to equilibrium). False if a stop
/// signal interrupted it. A relaxation that ends at the step limit has not reached the state: a NumericalError
/// naming the state and the block with the largest unbalanced force.
bool relax(RunContext& ctx, engine::World& world, std::vector<engine::BoundaryFaceLoad> loads, const std::string& state,
           std::int64_t& steps, engine::RunReport& report) {
  world.set_boundary_loads(std::move(loads));
  engine::MechanicsSettings m = ctx.kase.mechanics;
  m.boundaries.clear();
  m.mode = engine::RunMode::Relax;
  engine::RunControl control;
  control.stop = ctx.stop;
  const std::int64_t before = world.steps();
  const engine::RunReport rep = engine::run(world, m, {}, control);
  report = rep;
  steps += world.steps() - before;
  if (rep.stop_reason == "interrupted") return false;
  if (!rep.converged) {
    const engine::World::UnbalancedRatios u = world.unbalanced_ratios();
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  ": the relaxation did not reach equilibrium in %lld steps (unbalanced-force ratio %.3g, limit %.3g; "
                  "block %d '%s' worst): the blocks keep moving under it (the rock mass fails, or a block is free)",
                  static_cast<long long>(m.max_steps), rep.ratio_max, m.ratio_max, u.worst,
                  u.worst >= 0 ? world.name(u.worst).c_str() : "");
    throw NumericalError(state + " cannot be reached" + buf);
  }
  return true;
}

/// Largest |b - b_prev| / b over the elements, and the element where it is.
std::pair<double, std::size_t> largest_change(const std::vector<double>& b, const std::vector<double>& previous) {
  std::pair<double, std::size_t> worst{0.0, 0};
  for (std::size_t e = 0; e < b.size(); ++e) {
    const double c = std::abs(b[e] - previous[e]) / b[e];
    if (c > worst.first) worst = {c, e};
  }
  return worst;
}

/// The pressure on every pair from a face solve with hydraulic apertures `hydraulic` per element [Pa].
std::vector<double> flow_pressure(Coupled& m, std::span<const double> hydraulic, std::vector<std::string>& warnings) {
  const flow::FaceSolver::Result r = m.faces->solve(flow::element_transmissivity(hydraulic, m.fluid), &warnings);
  const std::vector<double> pe = flow::element_pressure(m.geometry.disc, r.solution.head, m.fluid.rho_g());
  return flow::pair_pressure(m.map, m.geometry.disc, m.geometry.network, pe, 0.0);
}

/// The apertures at one stress state: one-way, relax under the uniform joint pressure (if any) and read; two-way,
/// relax under the pressure of the last face solve until the apertures change by less than the tolerance.
StateResult solve_state(RunContext& ctx, Coupled& m, engine::World& world,
                        const std::vector<engine::BoundaryFaceLoad>& loads, bool must_relax, const std::string& name,
                        std::vector<std::string>& warnings) {
  const flow::CouplingSettings& k = m.settings.coupling;
  const flow::Discretisation& d = m.geometry.disc;
  const bool two_way = k.mode == "two-way";
  StateResult r;
  std::vector<double> pressure(m.map.pairs.size(), two_way && k.start == "zero" ? 0.0 : k.pore_pressure);
  if (two_way && k.start == "flow") {
    PartTimer t(r.parts.solve_s, r.parts.solve_cpu_s);
    std::vector<double> b0(d.elements());
    for (std::size_t e = 0; e < b0.size(); ++e)
      b0[e] = flow::hydraulic_aperture(m.geometry.apertures.mechanical[d.element_fracture[e]], m.settings.aperture);
    pressure = flow_pressure(m, b0, warnings);
  }
  const bool relaxes = must_relax || two_way || k.pore_pressure > 0;
  std::vector<double> previous;
  for (int it = 1;; ++it) {
    if (relaxes) {
      PartTimer t(r.parts.relax_s, r.parts.relax_cpu_s);
      if (!relax(ctx, world, m.joints.with_pressure(loads, pressure), name, r.steps, r.report)) {
        r.interrupted = true;
        return r;
      }
    }
    {
      PartTimer t(r.parts.update_s, r.parts.update_cpu_s);
      r.pairs = m.joints.read(world);
      r.apertures = flow::element_apertures(m.map, d, r.pairs, m.geometry.apertures.mechanical, k.residual_aperture,
                                            m.settings.aperture);
    }
    r.iterations = it;
    if (!two_way) break;
    if (it > 1) {
      const auto [change, e] = largest_change(r.apertures.mechanical, previous);
      r.change = change;
      if (change <= k.tolerance) break;
      if (it >= k.max_iterations) {
        char buf[300];
        std::snprintf(buf, sizeof buf,
                      ": two-way coupling did not converge in %d iterations: the largest aperture change is %.3g "
                      "(tolerance %.3g), on fracture %d (element %zu); raise max_iterations or lower relaxation",
                      k.max_iterations, change, k.tolerance, d.fracture_source[d.element_fracture[e]], e);
        throw NumericalError(name + buf);
      }
    } else if (it >= k.max_iterations) {
      throw NumericalError(name + ": two-way coupling needs at least two iterations (max_iterations = 1)");
    }
    previous = r.apertures.mechanical;
    std::vector<double> next;
    {
      PartTimer t(r.parts.solve_s, r.parts.solve_cpu_s);
      next = flow_pressure(m, r.apertures.hydraulic, warnings);
    }
    for (std::size_t p = 0; p < pressure.size(); ++p) pressure[p] += k.relaxation * (next[p] - pressure[p]);
  }
  {
    PartTimer t(r.parts.update_s, r.parts.update_cpu_s);
    r.transmissivity = flow::element_transmissivity(r.apertures.hydraulic, m.fluid);
  }
  PartTimer t(r.parts.solve_s, r.parts.solve_cpu_s);
  r.tensor = m.tensor.solve(r.transmissivity, m.fluid);
  if (!r.tensor.permeability.allFinite()) throw NumericalError(name + ": the permeability tensor is not finite");
  if (m.faces) r.face = m.faces->solve(r.transmissivity, &warnings);
  return r;
}

/// Area-weighted (mesh) or length-weighted (graph) mean, minimum and maximum of a per-element field.
json element_stats(const flow::FaceMap& map, const std::vector<double>& v) {
  double sum = 0, w = 0, lo = INFINITY, hi = -INFINITY;
  for (std::size_t e = 0; e < v.size(); ++e) {
    sum += map.extent[e] * v[e], w += map.extent[e];
    lo = std::min(lo, v[e]), hi = std::max(hi, v[e]);
  }
  if (v.empty()) return {{"mean", nullptr}, {"min", nullptr}, {"max", nullptr}};
  return {{"mean", w > 0 ? sum / w : 0.0}, {"min", lo}, {"max", hi}};
}

json state_json(std::size_t index, const flow::StressState* s, const StateResult& r, const Coupled& m) {
  json j;
  j["index"] = index;
  j["kind"] = s ? s->kind : "mechanics";
  j["stress"] = s ? json::array({s->stress.x(), s->stress.y(), s->stress.z()}) : json(nullptr);
  j["ratio"] = s ? json(s->ratio) : json(nullptr);
  j["tensor"] = tensor_json(r.tensor);
  j["principal"] = j["tensor"]["principal"];
  j["aperture"] = element_stats(m.map, r.apertures.mechanical);
  j["hydraulic_aperture"] = element_stats(m.map, r.apertures.hydraulic);
  j["closure"] = element_stats(m.map, r.apertures.closure);
  j["dilation"] = element_stats(m.map, r.apertures.dilation);
  j["at_residual"] = r.apertures.at_residual;
  j["residual_fractures"] = r.apertures.residual_fractures;
  int sliding = 0, sliding_sub = 0, contacts = 0, open = 0;
  for (const flow::PairState& p : r.pairs) {
    sliding += p.slipping > 0, sliding_sub += p.slipping, contacts += p.sub_contacts > 0, open += p.closure < 0;
  }
  j["joints"] = {{"pairs", r.pairs.size()},
                 {"in_contact", contacts},
                 {"open", open},
                 {"sliding", sliding},
                 {"sliding_sub_contacts", sliding_sub}};
  j["iterations"] = r.iterations;
  j["aperture_change"] = r.change;
  j["relax_steps"] = r.steps;
  if (r.face) {
    j["inflow"] = r.face->solution.inflow;
    j["outflow"] = r.face->solution.outflow;
    j["balance_error"] = r.face->solution.balance_error;
  }
  const Parts& p = r.parts;
  j["timing"] = {{"relax_s", p.relax_s},         {"update_s", p.update_s},         {"solve_s", p.solve_s},
                 {"relax_cpu_s", p.relax_cpu_s}, {"update_cpu_s", p.update_cpu_s}, {"solve_cpu_s", p.solve_cpu_s}};
  return j;
}

const std::vector<std::string> kCsvColumns = {"state",
                                              "kind",
                                              "sigma_x_Pa",
                                              "sigma_y_Pa",
                                              "sigma_z_Pa",
                                              "ratio",
                                              "k1_m2",
                                              "k2_m2",
                                              "k3_m2",
                                              "kxx_m2",
                                              "kyy_m2",
                                              "kzz_m2",
                                              "kxy_m2",
                                              "kxz_m2",
                                              "kyz_m2",
                                              "aperture_mean_m",
                                              "aperture_max_m",
                                              "aperture_min_m",
                                              "hydraulic_mean_m",
                                              "closure_mean_m",
                                              "dilation_mean_m",
                                              "dilation_max_m",
                                              "sliding_joints",
                                              "open_joints",
                                              "at_residual",
                                              "iterations",
                                              "relax_steps",
                                              "relax_cpu_s",
                                              "update_cpu_s",
                                              "solve_cpu_s"};

/// kind column: 0 isotropic, 1 ratio, 2 state, 3 the mechanics stage's state.
double kind_code(const std::string& k) { return k == "isotropic" ? 0 : k == "ratio" ? 1 : k == "state" ? 2 : 3; }

void write_csv(RunContext& ctx, const std::vector<json>& states) {
  io::CsvTable t(kCsvColumns);
  auto num = [](const json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  for (const json& s : states) {
    const json& k = s["tensor"]["symmetric"];
    const json& stress = s["stress"];
    t.add_row({num(s["index"]),
               kind_code(s["kind"]),
               stress.is_array() ? num(stress[0]) : std::nan(""),
               stress.is_array() ? num(stress[1]) : std::nan(""),
               stress.is_array() ? num(stress[2]) : std::nan(""),
               num(s["ratio"]),
               num(s["principal"][0]),
               num(s["principal"][1]),
               num(s["principal"][2]),
               num(k[0][0]),
               num(k[1][1]),
               num(k[2][2]),
               num(k[0][1]),
               num(k[0][2]),
               num(k[1][2]),
               num(s["aperture"]["mean"]),
               num(s["aperture"]["max"]),
               num(s["aperture"]["min"]),
               num(s["hydraulic_aperture"]["mean"]),
               num(s["closure"]["mean"]),
               num(s["dilation"]["mean"]),
               num(s["dilation"]["max"]),
               num(s["joints"]["sliding"]),
               num(s["joints"]["open"]),
               num(s["at_residual"]),
               num(s["iterations"]),
               num(s["relax_steps"]),
               num(s["timing"]["relax_cpu_s"]),
               num(s["timing"]["update_cpu_s"]),
               num(s["timing"]["solve_cpu_s"])});
  }
  t.write(ctx.out_dir / "flow_coupling.csv");
}

/// k1, k2, k3 against the stress ratio of the ratio states (Min et al. 2004) and against the stress of the
/// isotropic states.
void write_charts(RunContext& ctx, const std::vector<json>& states) {
  for (const char* kind : {"ratio", "isotropic"}) {
    std::vector<double> x;
    std::array<std::vector<double>, 3> k;
    for (const json& s : states) {
      if (s["kind"] != kind) continue;
      x.push_back(std::string(kind) == "ratio" ? s["ratio"].get<double>() : s["stress"][0].get<double>() / 1e6);
      for (int i = 0; i < 3; ++i) {
        const double v = s["principal"][i].get<double>();
        k[std::size_t(i)].push_back(v > 0 ? v : std::nan(""));
      }
    }
    if (x.empty()) continue;
    io::Chart c;
    const bool ratio = std::string(kind) == "ratio";
    c.title = ratio ? "principal permeability against stress ratio sigma_x / sigma_y (mean fixed)"
                    : "principal permeability against isotropic stress";
    c.x_label = ratio ? "sigma_x / sigma_y [-]" : "sigma [MPa]";
    c.y_label = "permeability [m^2]";
    c.log_y = true;
    for (int i = 0; i < 3; ++i)
      c.series.push_back({"k" + std::to_string(i + 1), x, k[std::size_t(i)], io::ChartSeries::Style::LinesPoints});
    const std::string file = ratio ? "flow_coupling_k_ratio.png" : "flow_coupling_k_isotropic.png";
    if (auto w = io::write_chart_png(c, ctx.out_dir / file)) io::add_warning(ctx.summary, *w);
  }
}

/// Node and element fields of one state for flow_state_NNN.h5.
std::pair<std::vector<io::FlowField>, std::vector<io::FlowField>> state_fields(const Coupled& m, const StateResult& r) {
  const flow::Discretisation& d = m.geometry.disc;
  const bool mesh = d.method == flow::Method::Mesh;
  std::vector<io::FlowField> node, element;
  element.push_back({"aperture", "m", 1, r.apertures.mechanical});
  element.push_back({"hydraulic_aperture", "m", 1, r.apertures.hydraulic});
  element.push_back({"closure", "m", 1, r.apertures.closure});
  element.push_back({"dilation", "m", 1, r.apertures.dilation});
  element.push_back({"transmissivity", "m^2/s", 1, r.transmissivity});
  for (int g = 0; g < 3; ++g) {
    const std::string axis(1, "xyz"[g]);
    node.push_back({"head_gradient_" + axis, "m", 1, r.tensor.heads[std::size_t(g)]});
    element.push_back({"flux_gradient_" + axis, mesh ? "m^2/s" : "m^3/s", mesh ? 3 : 1,
                       flow::element_flux(d, r.transmissivity, r.tensor.heads[std::size_t(g)])});
  }
  if (r.face) {
    node.push_back({"head", "m", 1, r.face->solution.head});
    io::FlowField p{"pressure", "Pa", 1, r.face->solution.head};
    for (std::size_t i = 0; i < d.nodes(); ++i) p.values[i] = m.fluid.rho_g() * (p.values[i] - d.node_xyz[3 * i + 2]);
    node.push_back(std::move(p));
    element.push_back({"flux", mesh ? "m^2/s" : "m^3/s", mesh ? 3 : 1,
                       flow::element_flux(d, r.transmissivity, r.face->solution.head)});
  }
  return {node, element};
}

io::SnapshotRecord block_snapshot(const engine::World& w, std::size_t blocks, double time) {
  io::SnapshotRecord r;
  r.time = time;
  for (BodyId i = 0; i < BodyId(blocks); ++i) {
    const Vec3& p = w.position(i);
    const Quat q = w.rotation_since_start(i);
    const Vec3& u = w.velocity(i);
    r.centroids.insert(r.centroids.end(), {p.x(), p.y(), p.z()});
    r.rotations.insert(r.rotations.end(), {q.w(), q.x(), q.y(), q.z()});
    r.velocity.insert(r.velocity.end(), {u.x(), u.y(), u.z()});
  }
  return r;
}

void write_snapshot(RunContext& ctx, const io::SnapshotRecord& r) {
  if (ctx.results) ctx.results->add_snapshot(r.time, r.centroids, r.rotations, {{"velocity", "m/s", 3, r.velocity}});
}

/// The checkpoint after a finished state: the world at its end and the states finished so far.
void write_checkpoint(RunContext& ctx, const engine::World& world, const engine::RunReport& report,
                      const std::string& case_json, std::uint64_t geometry_hash, const std::vector<json>& done,
                      const std::vector<io::SnapshotRecord>& snapshots) {
  if (ctx.checkpoint_path.empty()) return;
  const auto* contacts = dynamic_cast<const engine::ContactModel*>(world.interactions());
  io::Checkpoint cp;
  cp.talus_version = kVersion;
  cp.case_json = case_json;
  cp.case_hash = io::text_hash(case_json);
  cp.seed = ctx.kase.seed;
  cp.body_count = world.body_count();
  cp.geometry_hash = geometry_hash;
  cp.world = world.export_state();
  cp.contacts = contacts->export_state();
  cp.run = report;
  cp.run.steps = world.steps();
  cp.run.time = world.time();
  cp.snapshots = snapshots;
  cp.study_json = json{{"states", done}}.dump();
  try {
    io::write_checkpoint(ctx.checkpoint_path, cp);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write checkpoint " + ctx.checkpoint_path.string() + ": " + e.what());
  }
  json& s = ctx.summary["checkpoint"];
  const std::int64_t written = s.contains("written") ? s["written"].get<std::int64_t>() + 1 : 1;
  s = {{"file", ctx.checkpoint_path.string()}, {"written", written}, {"state", done.size()}};
}

/// The states a checkpoint finished; the world and its contacts take its state.
std::vector<json> restore(RunContext& ctx, engine::World& world, const std::string& case_json,
                          std::vector<io::SnapshotRecord>& snapshots) {
  const std::string file = ctx.restart_from.string();
  const io::Checkpoint cp = io::read_checkpoint(ctx.restart_from);
  io::check_checkpoint_matches(cp, ctx.restart_from, case_json, ctx.kase.seed, world);
  if (cp.study_json.empty())
    throw InputError(file, 0, "", "the checkpoint holds a mechanics run, not the stress study of [flow.coupling]");
  try {
    world.import_state(cp.world);
    dynamic_cast<engine::ContactModel*>(world.interactions())->import_state(cp.contacts);
  } catch (const InputError& e) {
    throw InputError(file, 0, "", e.what());
  }
  std::vector<json> done;
  try {
    const json record = json::parse(cp.study_json);  // kept alive: the loop reads into it
    for (const json& s : record.at("states")) done.push_back(s);
  } catch (const std::exception& e) {
    throw InputError(file, 0, "", std::string("the study record of the checkpoint is damaged: ") + e.what());
  }
  snapshots = cp.snapshots;
  for (const io::SnapshotRecord& r : snapshots) write_snapshot(ctx, r);
  ctx.summary["restart"] = {{"file", file}, {"state", done.size()}};
  return done;
}

void check_inputs(const RunContext& ctx, bool study) {
  const io::Case& c = ctx.kase;
  if (!ctx.model)
    throw InputError(c.file, 0, "flow.coupling",
                     "apertures from the mechanics need the blocks: list \"cut\" before \"flow\" in [case] stages");
  if (study && ctx.world)
    throw InputError(c.file, 0, "flow.coupling",
                     "the stress states of [flow.coupling] relax a world of their own: remove the 'mechanics' stage, "
                     "or remove the states to read the state the mechanics stage leaves");
  if (!study && !ctx.world)
    throw InputError(c.file, 0, "flow.coupling",
                     "no stress state: give states in [flow.coupling] (isotropic, ratios or [[flow.coupling.state]]), "
                     "or run a 'mechanics' stage before 'flow'");
}

/// Adds the warnings not yet in the summary, and clears `warnings`.
void flush(RunContext& ctx, std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) {
    const std::string text = "flow: " + w;
    const json& all = ctx.summary.contains("warnings") ? ctx.summary["warnings"] : json::array();
    if (std::find(all.begin(), all.end(), json(text)) == all.end()) io::add_warning(ctx.summary, text);
  }
  warnings.clear();
}

}  // namespace

void run_coupled_flow(RunContext& ctx) {
  const io::Case& c = ctx.kase;
  const flow::CouplingSettings& k = c.flow.coupling;
  const bool study = !k.states.empty();
  check_inputs(ctx, study);
  const blocks::Model& model = *ctx.model;
  Stopwatch build;
  const double build_cpu = cpu_seconds();
  Coupled m(c, model);
  const double build_s = build.seconds(), build_cpu_s = cpu_seconds() - build_cpu;
  const flow::Discretisation& d = m.geometry.disc;
  for (std::size_t f = 0; f < m.geometry.apertures.mechanical.size(); ++f)
    if (m.geometry.apertures.mechanical[f] < k.residual_aperture)
      throw InputError(c.file, 0, "flow.coupling.residual_aperture",
                       "the residual aperture " + std::to_string(k.residual_aperture) +
                           " m is above the aperture of fracture " +
                           std::to_string(m.geometry.network.fractures[f].source) + " (" +
                           std::to_string(m.geometry.apertures.mechanical[f]) + " m)");
  std::vector<std::string> warnings = m.geometry.warnings;
  flush(ctx, warnings);
  if (m.map.unmatched > 0) {
    std::string ids;
    for (std::size_t i = 0; i < m.map.unmatched_fractures.size() && i < 10; ++i)
      ids += (i ? ", " : "") + std::to_string(m.map.unmatched_fractures[i]);
    warnings.push_back(std::to_string(m.map.unmatched) + " flow elements (fractures " + ids +
                       ") lie partly on no face between blocks (a cut skipped as a sliver): they keep their aperture "
                       "there");
  }

  std::optional<engine::World> own;
  if (study) own.emplace(build_study_world(model, c));
  engine::World& world = study ? *own : *ctx.world;
  const std::string case_json = io::toml_to_json(c.resolved).dump();
  const std::uint64_t geometry_hash = world.geometry_hash();
  StressFaces faces;
  if (study) faces = stress_faces(world, model, c);
  const std::vector<engine::BoundaryFaceLoad> mechanics_loads =
      study ? std::vector<engine::BoundaryFaceLoad>{} : world.boundary_loads();
  std::vector<io::SnapshotRecord> snapshots;
  std::vector<json> done;
  if (study && !ctx.restart_from.empty()) done = restore(ctx, world, case_json, snapshots);

  const std::string stem = "flow";
  io::write_coupled_mesh(ctx.out_dir, stem, m.geometry.network, d, c.name);
  json& f = ctx.summary["flow"];
  f["discretisation"] = c.flow.discretisation;
  f["solver"] = m.geometry.solver;
  f["network"] = network_json(m.geometry.network);
  f["nodes"] = d.nodes();
  f["elements"] = d.elements();
  f["couplings"] = d.couplings();
  if (d.method == flow::Method::Mesh) f["element_size"] = m.geometry.element_size;
  f["results"] = stem + ".xdmf";
  json& j = f["coupling"];
  j["mode"] = k.mode;
  j["residual_aperture"] = k.residual_aperture;
  j["face_pairs"] = m.map.pairs.size();
  j["unmatched_elements"] = m.map.unmatched;
  j["states"] = json::array();
  for (const json& s : done) j["states"].push_back(s);

  const std::size_t count = study ? k.states.size() : 1;
  Parts total;
  std::vector<std::size_t> written;
  for (std::size_t i = 0; i < done.size(); ++i)
    if (std::filesystem::exists(ctx.out_dir / io::coupled_state_file(stem, i))) written.push_back(i);
  std::vector<io::FlowField> node_meta, element_meta;
  // The totals, also when a state fails.
  const auto finish = [&] {
    j["states_done"] = done.size();
    j["states_total"] = count;
    j["network_builds"] = 1;
    j["systems"] = {{"tensor_factorisations", m.tensor.system().factorisations()},
                    {"face_factorisations", m.faces ? m.faces->system().factorisations() : 0},
                    {"analyses", m.faces ? 2 : 1}};
    j["timing"] = {{"build_s", build_s},
                   {"build_cpu_s", build_cpu_s},
                   {"network_cpu_s", m.geometry.network_cpu_s},
                   {"discretise_cpu_s", m.geometry.discretise_cpu_s},
                   {"relax_s", total.relax_s},
                   {"update_s", total.update_s},
                   {"solve_s", total.solve_s},
                   {"relax_cpu_s", total.relax_cpu_s},
                   {"update_cpu_s", total.update_cpu_s},
                   {"solve_cpu_s", total.solve_cpu_s}};
    j["csv"] = "flow_coupling.csv";
    json stages = json::object();
    for (const auto& [name, sec] : world.stage_times().seconds()) stages[name + "_s"] = sec;
    j["stage_times"] = stages;
    j["relax_steps"] = world.steps();
    flush(ctx, warnings);
  };
  ctx.progress.begin("flow coupling", double(count));
  bool interrupted = false;
  for (std::size_t i = done.size(); i < count; ++i) {
    const flow::StressState* s = study ? &k.states[i] : nullptr;
    const std::string name = state_name(i, s);
    std::vector<engine::BoundaryFaceLoad> loads = study ? stress_loads(faces, s->stress) : mechanics_loads;
    StateResult r;
    try {
      r = solve_state(ctx, m, world, loads, study, name, warnings);
    } catch (...) {
      ctx.progress.end();
      finish();
      throw;
    }
    if (r.interrupted) {
      interrupted = true;
      break;
    }
    const json sj = state_json(i, s, r, m);
    done.push_back(sj);
    j["states"].push_back(sj);
    f["tensor"] = sj["tensor"];
    if (r.apertures.at_residual > 0) {
      std::string ids;
      for (std::size_t q = 0; q < r.apertures.residual_fractures.size() && q < 10; ++q)
        ids += (q ? ", " : "") + std::to_string(r.apertures.residual_fractures[q]);
      warnings.push_back(name + ": " + std::to_string(r.apertures.at_residual) + " elements of fractures " + ids +
                         " would close below the residual aperture (by up to " +
                         std::to_string(r.apertures.residual_excess) + " m): held at " +
                         std::to_string(k.residual_aperture) + " m");
    }
    const Parts& p = r.parts;
    total.relax_s += p.relax_s, total.update_s += p.update_s, total.solve_s += p.solve_s;
    total.relax_cpu_s += p.relax_cpu_s, total.update_cpu_s += p.update_cpu_s, total.solve_cpu_s += p.solve_cpu_s;
    const auto [node, element] = state_fields(m, r);
    io::write_coupled_state(ctx.out_dir, stem, i, node, element);
    node_meta = node, element_meta = element;
    written.push_back(i);
    io::write_coupled_xdmf(ctx.out_dir, stem, d, written, node_meta, element_meta);
    write_csv(ctx, done);
    write_charts(ctx, done);
    if (study) {
      snapshots.push_back(block_snapshot(world, model.blocks.size(), double(i)));
      write_snapshot(ctx, snapshots.back());
      write_checkpoint(ctx, world, r.report, case_json, geometry_hash, done, snapshots);
    }
    flush(ctx, warnings);
    ctx.progress.update(double(i + 1));
  }
  ctx.progress.end();
  ctx.interrupted = ctx.interrupted || interrupted;
  finish();
}

}  // namespace talus::app
