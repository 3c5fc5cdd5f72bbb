// Block-steps per second of the explicit engine (docs/performance/engine.md, "Throughput").
//
// CubeBed: the YADE peer scene (tests/support/cube_bed.hpp): a bed of perturbed unit cubes relaxing under gravity in
// a walled box, local damping 0.3, dt = 1.5e-3 s, kn = 5e7 Pa/m (YADE's volumetric kn = young/2 =
// 5e7 N/m^3 times the overlap area gives the same force per unit area and closure), ks = 1.25e7 Pa/m.
// Arguments: blocks along x, y, z; friction angle [deg]; geometry update distance [um] (0 = narrow phase
// every step, as YADE's verletDist = 0); untimed settling steps from the lattice (the bed falls and packs)
// before the timed steps of the packed, still-moving bed.
//
// RockMass: the dense 10,000-block jointed rock mass of the throughput target (tests/support/rock_mass.hpp), see RockMass().
//
//   bench_engine --benchmark_filter='CubeBed|RockMass'
#include <algorithm>
#include <benchmark/benchmark.h>
#include <fstream>
#include <string>

#include <omp.h>

#include "engine/contacts.hpp"
#include "engine/contact_kernel.hpp"
#include "engine/free_body_kernel.hpp"
#include "engine/run.hpp"
#include "support/cube_bed.hpp"
#include "support/rock_mass.hpp"

using namespace talus;
using namespace talus::engine;

namespace {

struct Bed {
  scenes::CubeScene scene;
  ContactModel* contacts = nullptr;
};

Bed make_bed(int nx, int ny, int nz, double phi_deg, double update_distance, int settle) {
  Bed b{scenes::cube_scene(nx, ny, nz)};
  ContactModelSettings cs;
  cs.joint.normal_stiffness = 5e7;
  cs.joint.shear_stiffness = 1.25e7;
  cs.joint.friction_angle = phi_deg;
  cs.geometry_update_distance = update_distance;
  b.contacts = install_contacts(b.scene.world, cs);
  b.scene.world.set_damping(DampingKind::Local, 0.3);
  for (int n = 0; n < settle; ++n) b.scene.world.step(1.5e-3);
  return b;
}

/// Counters of the timed steps: rate, stage shares (wall time), sub-contacts, detections.
void report(benchmark::State& state, const World& w, const ContactModel& contacts, int free_blocks,
            const StageTimes& before, std::uint64_t detections_before, std::uint64_t rebuilds_before,
            std::uint64_t lanes_before) {
  double total = 0;
  auto delta = [&](const std::string& name, double sec) {
    return sec - (before.seconds().count(name) ? before.seconds().at(name) : 0.0);
  };
  for (const auto& [name, sec] : w.stage_times().seconds())
    if (name != "contacts") total += delta(name, sec);
  for (const auto& [name, sec] : w.stage_times().seconds())
    if (name != "contacts") state.counters["share_" + name] = delta(name, sec) / total;
  const double bodies = free_blocks;
  const double steps = double(state.iterations());
  state.counters["bodies"] = bodies;
  state.counters["block_steps_per_s"] = benchmark::Counter(bodies * steps, benchmark::Counter::kIsRate);
  state.counters["sub_contacts_per_body"] = double(contacts.sub_contacts().size()) / bodies;
  state.counters["detections_per_step"] = double(contacts.detections() - detections_before) / steps;
  state.counters["broad_rebuilds_per_step"] = double(contacts.broad_phase_rebuilds() - rebuilds_before) / steps;
  // Sub-contact steps of the vector law kernel per sub-contact of the last step and per step [-].
  state.counters["vector_lane_share"] = double(contacts.vector_lanes() - lanes_before) /
      (steps * std::max<double>(1.0, double(contacts.sub_contacts().size())));
  state.counters["threads"] = omp_get_max_threads();
  double vmean = 0;
  for (BodyId i = 0; i < w.body_count(); ++i)
    if (!w.fixed(i)) vmean += w.velocity(i).norm();
  state.counters["mean_speed"] = vmean / bodies;
  state.counters["ratio_max"] = w.unbalanced_ratios().max;
}

void CubeBed(benchmark::State& state) {
  const int nx = static_cast<int>(state.range(0)), ny = static_cast<int>(state.range(1)),
            nz = static_cast<int>(state.range(2));
  const double phi = static_cast<double>(state.range(3));
  const double update = 1e-6 * static_cast<double>(state.range(4));
  const int settle = static_cast<int>(state.range(5));
  Bed b = make_bed(nx, ny, nz, phi, update, settle);
  World& w = b.scene.world;
  const std::uint64_t det0 = b.contacts->detections(), reb0 = b.contacts->broad_phase_rebuilds(),
                      lanes0 = b.contacts->vector_lanes();
  const StageTimes before = w.stage_times();
  for (auto _ : state) w.step(1.5e-3);
  report(state, w, *b.contacts, b.scene.blocks, before, det0, reb0, lanes0);
}

/// The jointed rock mass of tests/support/rock_mass.hpp relaxing from the unloaded state: LinearCoulomb joints
/// (kn = 1e10 Pa/m, ks = 1e9 Pa/m, friction 30 deg, no cohesion), local damping 0.8, dt = 0.5 x the
/// automatic critical estimate (the defaults of a relax run). Arguments: blocks per edge n, geometry update
/// distance [um], untimed warm-up steps. The timed window is the `Iterations` steps after the warm-up.
void RockMass(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  scenes::RockMassScene scene = scenes::rock_mass_scene(n);
  World& w = scene.world;
  ContactModel* contacts = install_contacts(w, scenes::rock_mass_contacts(1e-6 * static_cast<double>(state.range(1))));
  w.set_damping(DampingKind::Local, 0.8);
  CriticalStep critical;
  const double dt = choose_time_step(w, MechanicsSettings{}, critical);
  for (int k = 0; k < state.range(2); ++k) w.step(dt);
  const std::uint64_t det0 = contacts->detections(), reb0 = contacts->broad_phase_rebuilds(),
                      lanes0 = contacts->vector_lanes();
  const std::uint64_t tests0 = contacts->counters().pairs_tested;
  const StageTimes before = w.stage_times();
  for (auto _ : state) w.step(dt);
  report(state, w, *contacts, scene.free_blocks, before, det0, reb0, lanes0);
  state.counters["dt"] = dt;
  state.counters["pair_tests_per_step"] =
      double(contacts->counters().pairs_tested - tests0) / double(state.iterations());
}

}  // namespace

// Like-for-like with the YADE peer: N = 1000 (10 x 10 x 10), frictionless and tan(phi) = 0.5, narrow
// phase every step; then the same with incremental contact updates (geometry update distance 1 mm).
BENCHMARK(CubeBed)
    ->Args({10, 10, 10, 0, 0, 1500})
    ->Args({10, 10, 10, 27, 0, 1500})
    ->Args({10, 10, 10, 27, 1000, 1500})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(100);
// The 10,000-block assembly (20 x 20 x 25), timed after 300 settling steps (0.45 s: the lower layers
// have landed and pack, the upper ones still fall).
BENCHMARK(CubeBed)->Args({20, 20, 25, 27, 0, 300})->Unit(benchmark::kMillisecond)->Iterations(20);
// The dense 10,000-block rock mass (22^3 blocks, 10,164 free): narrow phase every step, and geometry
// update distance 1 mm (no block moves 1 mm: the joints close by < 0.1 mm; the edge and corner ties of the
// settling mass are re-detected by the normal-margin rule, ~8.2k pairs per step); 10 warm-up steps, then
// 100 timed steps.
BENCHMARK(RockMass)->Args({22, 0, 10})->Args({22, 1000, 10})->Unit(benchmark::kMillisecond)->Iterations(100);

// The host in the output's context: the same code runs 2.6-2.9x faster on a Zen 5 than on a Zen 3
// (docs/performance/engine.md), so a figure names its CPU and the kernel widths it ran.
void add_host_context() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, name, family, model;
  const auto value = [&](const std::string& key, std::string& out) {
    if (out.empty() && line.rfind(key, 0) == 0 && line.find(':') != std::string::npos)
      out = line.substr(line.find(':') + 2);
  };
  while (std::getline(cpuinfo, line) && (name.empty() || family.empty() || model.empty())) {
    value("model name", name);
    value("cpu family", family);
    if (line.rfind("model\t", 0) == 0) value("model", model);
  }
  benchmark::AddCustomContext("cpu", name + " (family " + family + ", model " + model + ")");
  int law = 0, free_body = 0;
  detail::kept_coulomb_kernel(0, law);
  detail::free_body_kernel(0, free_body);
  benchmark::AddCustomContext("law_kernel_lanes", std::to_string(law));
  benchmark::AddCustomContext("free_body_kernel_lanes", std::to_string(free_body));
}

int main(int argc, char** argv) {
  add_host_context();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
