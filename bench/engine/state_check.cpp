// Bitwise fingerprint of a few engine runs, for A/B checks of changes that must not change results
// (docs/performance/engine.md, "Commands"). Each scene runs a fixed number of steps and prints the world
// state hash (World::state_hash), a hash of the complete exported contact state (ContactModel::export_state:
// every sub-contact array with its joint history, keep/fresh flags, previous normals, detection poses) and
// the energy ledger in hexadecimal floating point. Two builds give the same results iff the lines match.
//
//   OMP_NUM_THREADS=1 build/bin/engine_state_check > a.txt   (old build, then new build)  ;  diff a.txt b.txt
//   build/bin/engine_state_check --stats   also prints sub-contact statistics of the last step
//   build/bin/engine_state_check --time 22 1000 [steps]   min / median step and stage times of RockMass, and
//                                                          its narrow-phase pair tests per step
//   valgrind --tool=callgrind build/bin/engine_state_check --only rock8_d1mm   instruction counts of one scene
//   build/bin/engine_state_check --simd N   the same scenes under SIMD setting N (World::set_simd_lanes: 0, 1, 4,
//                                           8); every setting must print the same lines
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <cstring>
#include <string>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "support/cube_bed.hpp"
#include "support/rock_mass.hpp"

using namespace talus;
using namespace talus::engine;

namespace {

int g_simd_lanes = simd::kWidest;  // --simd

struct Hash {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= b[k];
      h *= 1099511628211ULL;
    }
  }
  template <class T, class Alloc>
  void vec(const std::vector<T, Alloc>& v) {
    const std::size_t n = v.size();
    bytes(&n, sizeof n);
    if (n) bytes(v.data(), n * sizeof(T));
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
};

std::uint64_t contact_hash(const ContactModelState& s) {
  Hash h;
  const SubContactArrays& c = s.current;
  h.vec(c.a), h.vec(c.b), h.vec(c.feature), h.vec(c.type), h.vec(c.point), h.vec(c.normal), h.vec(c.area);
  h.vec(c.overlap);
  // The history field by field in the order of the record's first layout, so that fingerprints do not depend on
  // the layout: two fields of that layout that no law wrote (a normal stress and an overlap of the last step)
  // hash as the zeros they held; a field added since (the dilation) does not enter the fingerprint.
  const std::size_t nh = c.history.size();
  h.value(nh);
  const double never_written = 0.0;
  for (const joints::ContactHistory& r : c.history) {
    h.value(r.shear), h.value(r.shear_displacement), h.value(r.normal_shift), h.value(never_written);
    h.value(never_written), h.value(r.plastic_shear), h.value(r.friction_state), h.value(r.reversal_factor);
    h.value(r.last_direction), h.value(r.state), h.value(r.padding);
  }
  h.vec(c.force), h.vec(c.normal_force), h.vec(c.elastic), h.vec(c.events);
  h.vec(c.normal_margin), h.vec(c.drift);
  h.vec(s.slots.normal_old), h.vec(s.slots.fresh), h.vec(s.slots.keep), h.vec(s.detected.position);
  for (const Quat& q : s.detected.orientation) h.bytes(q.coeffs().data(), 4 * sizeof(double));
  for (const blocks::Aabb& b : s.broad_phase_bounds)
    h.bytes(b.min.data(), 3 * sizeof(double)), h.bytes(b.max.data(), 3 * sizeof(double));
  h.value(s.broad_phase_rebuilds), h.value(s.counters.pairs_tested), h.value(s.need_detection),
      h.value(s.first_evaluation);
  h.value(s.detections), h.value(s.last_dt), h.value(s.elastic), h.value(s.friction), h.value(s.viscous);
  return h.h;
}

void print(const char* name, int steps, const World& w, const ContactModel& c, bool stats) {
  const EnergyLedger& e = w.energy();
  std::printf(
      "%-16s steps %4d world %016llx contacts %016llx sub %zu det %llu kin %a ela %a gra %a fri %a dam %a work %a\n",
      name, steps, static_cast<unsigned long long>(w.state_hash()),
      static_cast<unsigned long long>(contact_hash(c.export_state())), c.sub_contacts().size(),
      static_cast<unsigned long long>(c.detections()), e.kinetic, e.elastic, e.gravity, e.friction, e.damping,
      e.contact_work);
  if (!stats) return;
  const SubContactArrays& s = c.sub_contacts();
  std::size_t open = 0, open_clean = 0, separated = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const joints::ContactHistory& h = s.history[k];
    const bool no_shear = h.shear[0] == 0 && h.shear[1] == 0 && h.shear[2] == 0;
    if (s.overlap[k] + h.normal_shift < 0) {
      ++open;
      if (no_shear) ++open_clean;
    }
    if (s.events[k] & joints::kSeparated) ++separated;
  }
  std::printf("  sub-contacts %zu: open %zu (no elastic shear %zu), separated last step %zu\n", s.size(), open,
              open_clean, separated);
}

void rock_mass(const char* name, int n, double update_distance, int steps, bool bonded, bool stats) {
  scenes::RockMassScene scene = scenes::rock_mass_scene(n);
  World& w = scene.world;
  w.set_simd_lanes(g_simd_lanes);
  ContactModelSettings cs = scenes::rock_mass_contacts(update_distance);
  if (bonded) {  // peak and residual strength, dilation, contact dashpots
    cs.joint.cohesion = 2e4;
    cs.joint.tensile_strength = 1e4;
    cs.joint.residual_friction_angle = 25.0;
    cs.joint.dilation_angle = 5.0;
    cs.contact_damping = 0.2;
  }
  ContactModel* contacts = install_contacts(w, cs);
  w.set_damping(DampingKind::Local, 0.8);
  CriticalStep critical;
  const double dt = choose_time_step(w, MechanicsSettings{}, critical);
  for (int k = 0; k < steps; ++k) w.step(dt);
  print(name, steps, w, *contacts, stats);
}

void cube_bed(const char* name, int n, double update_distance, int steps, bool stats) {
  scenes::CubeScene scene = scenes::cube_scene(n, n, n);
  World& w = scene.world;
  w.set_simd_lanes(g_simd_lanes);
  ContactModelSettings cs;
  cs.joint.normal_stiffness = 5e7;
  cs.joint.shear_stiffness = 1.25e7;
  cs.joint.friction_angle = 27.0;
  cs.contact_damping = 0.2;
  cs.geometry_update_distance = update_distance;
  ContactModel* contacts = install_contacts(w, cs);
  w.set_damping(DampingKind::Local, 0.3);
  for (int k = 0; k < steps; ++k) w.step(1.5e-3);
  print(name, steps, w, *contacts, stats);
}

/// Per-step timing of the RockMass benchmark scene (bench_engine.cpp, RockMass): n^3 blocks, update
/// distance d, 10 warm-up steps, then `steps` timed steps; prints the minimum and the median over the steps
/// of the step time and of each stage. The minimum is the cost of an undisturbed step: on a shared machine
/// it scatters far less than a mean.
void time_rock_mass(int n, double update_distance, int steps) {
  scenes::RockMassScene scene = scenes::rock_mass_scene(n);
  World& w = scene.world;
  w.set_simd_lanes(g_simd_lanes);
  ContactModel* contacts = install_contacts(w, scenes::rock_mass_contacts(update_distance));
  w.set_damping(DampingKind::Local, 0.8);
  CriticalStep critical;
  const double dt = choose_time_step(w, MechanicsSettings{}, critical);
  for (int k = 0; k < 10; ++k) w.step(dt);
  const std::uint64_t tested_before = contacts->counters().pairs_tested, detections_before = contacts->detections();
  std::map<std::string, std::vector<double>> per_stage;
  std::vector<double> step_time;
  for (int k = 0; k < steps; ++k) {
    const std::map<std::string, double> before = w.stage_times().seconds();
    const auto t0 = std::chrono::steady_clock::now();
    w.step(dt);
    step_time.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    for (const auto& [name, sec] : w.stage_times().seconds())
      per_stage[name].push_back(sec - (before.count(name) ? before.at(name) : 0.0));
  }
  const auto show = [&](const std::string& name, std::vector<double> v) {
    std::sort(v.begin(), v.end());
    std::printf("  %-24s min %8.3f ms  median %8.3f ms\n", name.c_str(), 1e3 * v.front(), 1e3 * v[v.size() / 2]);
  };
  if (std::getenv("TALUS_STEP_TIMES"))  // one line per step, for per-step minima over several runs
    for (int k = 0; k < steps; ++k) {
      std::printf("step %d %.6e", k, step_time[static_cast<std::size_t>(k)]);
      for (const auto& [name, v] : per_stage) std::printf(" %s %.6e", name.c_str(), v[static_cast<std::size_t>(k)]);
      std::printf("\n");
    }
  {  // what the last step's list holds: sub-contacts per block, those without area, by contact type
    const SubContactArrays& sc = contacts->sub_contacts();
    std::map<int, std::pair<std::size_t, std::size_t>> by_type;  // type -> (count, of them area 0)
    for (std::size_t k = 0; k < sc.size(); ++k) {
      auto& t = by_type[static_cast<int>(sc.type[k])];
      ++t.first;
      t.second += sc.area[k] == 0.0 ? 1 : 0;
    }
    std::printf("sub-contacts %zu (%.2f per free block); by type (count, area 0):", sc.size(),
                double(sc.size()) / scene.free_blocks);
    for (const auto& [type, c] : by_type) std::printf(" %d: %zu, %zu;", type, c.first, c.second);
    std::printf("\n");
  }
  std::printf("narrow phase: %.1f pair tests per step, %llu of %d steps with a detection\n",
              double(contacts->counters().pairs_tested - tested_before) / steps,
              static_cast<unsigned long long>(contacts->detections() - detections_before), steps);
  std::sort(step_time.begin(), step_time.end());
  std::printf("RockMass n %d d %g m, %d free blocks, %d steps: block-steps/s %.0f (min step) %.0f (median step)\n", n,
              update_distance, scene.free_blocks, steps, scene.free_blocks / step_time.front(),
              scene.free_blocks / step_time[step_time.size() / 2]);
  show("step", step_time);
  for (const auto& [name, v] : per_stage) show(name, v);
}

}  // namespace

int main(int argc, char** argv) {
  bool stats = false;
  std::string only;  // --only NAME runs one scene (e.g. under callgrind)
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--stats") == 0) stats = true;
    if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc) only = argv[++i];
    if (std::strcmp(argv[i], "--simd") == 0 && i + 1 < argc) g_simd_lanes = std::atoi(argv[++i]);
    if (std::strcmp(argv[i], "--time") == 0 && i + 2 < argc) {  // --time N D_UM: RockMass N^3, update distance D [um]
      const int n = std::atoi(argv[i + 1]);
      const double d = 1e-6 * std::atof(argv[i + 2]);
      time_rock_mass(n, d, i + 3 < argc ? std::atoi(argv[i + 3]) : 100);
      return 0;
    }
  }
  const auto run = [&](const char* name) { return only.empty() || only == name; };
  if (run("rock8_d0")) rock_mass("rock8_d0", 8, 0.0, 40, false, stats);
  if (run("rock8_d1mm")) rock_mass("rock8_d1mm", 8, 1e-3, 300, false, stats);
  if (run("rock6_bond_d1mm")) rock_mass("rock6_bond_d1mm", 6, 1e-3, 300, true, stats);
  if (run("rock6_bond_d0")) rock_mass("rock6_bond_d0", 6, 0.0, 100, true, stats);
  if (run("cubes4_d0")) cube_bed("cubes4_d0", 4, 0.0, 400, stats);
  if (run("cubes4_d1mm")) cube_bed("cubes4_d1mm", 4, 1e-3, 400, stats);
  return 0;
}
