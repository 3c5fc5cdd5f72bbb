// Bitwise fingerprint of a few engine runs, for A/B checks of changes that must not change results
// (docs/performance/engine.md, "Session 3"). Each scene runs a fixed number of steps and prints the world
// state hash (World::state_hash), a hash of the complete exported contact state (ContactModel::export_state:
// every sub-contact array with its joint history, keep/fresh flags, previous normals, detection poses) and
// the energy ledger in hexadecimal floating point. Two builds give the same results iff the lines match.
//
//   OMP_NUM_THREADS=1 build/bin/engine_state_check > a.txt   (old build, then new build)  ;  diff a.txt b.txt
//   build/bin/engine_state_check --stats   also prints sub-contact statistics of the last step
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "scene_cubes.hpp"
#include "scene_rock_mass.hpp"

using namespace talus;
using namespace talus::engine;

namespace {

struct Hash {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= b[k];
      h *= 1099511628211ULL;
    }
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    const std::size_t n = v.size();
    bytes(&n, sizeof n);
    if (n) bytes(v.data(), n * sizeof(T));
  }
  template <class T>
  void value(const T& v) { bytes(&v, sizeof v); }
};

std::uint64_t contact_hash(const ContactModelState& s) {
  Hash h;
  const SubContactArrays& c = s.current;
  h.vec(c.a), h.vec(c.b), h.vec(c.feature), h.vec(c.type), h.vec(c.point), h.vec(c.normal), h.vec(c.area);
  h.vec(c.overlap), h.vec(c.history), h.vec(c.force), h.vec(c.normal_force), h.vec(c.elastic), h.vec(c.events);
  h.vec(c.normal_margin), h.vec(c.drift);
  h.vec(s.normal_old), h.vec(s.fresh), h.vec(s.keep), h.vec(s.detected_position);
  for (const Quat& q : s.detected_orientation) h.bytes(q.coeffs().data(), 4 * sizeof(double));
  for (const blocks::Aabb& b : s.broad_phase_bounds) h.bytes(b.min.data(), 3 * sizeof(double)), h.bytes(b.max.data(), 3 * sizeof(double));
  h.value(s.broad_phase_rebuilds), h.value(s.counters.pairs_tested), h.value(s.need_detection), h.value(s.first_evaluation);
  h.value(s.detections), h.value(s.last_dt), h.value(s.elastic), h.value(s.friction), h.value(s.viscous);
  return h.h;
}

void print(const char* name, int steps, const World& w, const ContactModel& c, bool stats) {
  const EnergyLedger& e = w.energy();
  std::printf("%-16s steps %4d world %016llx contacts %016llx sub %zu det %llu kin %a ela %a gra %a fri %a dam %a work %a\n",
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
  std::printf("  sub-contacts %zu: open %zu (no elastic shear %zu), separated last step %zu\n", s.size(), open, open_clean,
              separated);
}

void rock_mass(const char* name, int n, double update_distance, int steps, bool bonded, bool stats) {
  bench::RockMassScene scene = bench::rock_mass_scene(n);
  World& w = scene.world;
  ContactModelSettings cs;
  cs.joint.normal_stiffness = 1e10;
  cs.joint.shear_stiffness = 1e9;
  cs.joint.friction_angle = 30.0;
  cs.geometry_update_distance = update_distance;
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
  bench::CubeScene scene = bench::cube_scene(n, n, n);
  World& w = scene.world;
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

}  // namespace

int main(int argc, char** argv) {
  const bool stats = argc > 1 && std::strcmp(argv[1], "--stats") == 0;
  rock_mass("rock8_d0", 8, 0.0, 40, false, stats);
  rock_mass("rock8_d1mm", 8, 1e-3, 300, false, stats);
  rock_mass("rock6_bond_d1mm", 6, 1e-3, 300, true, stats);
  rock_mass("rock6_bond_d0", 6, 0.0, 100, true, stats);
  cube_bed("cubes4_d0", 4, 0.0, 400, stats);
  cube_bed("cubes4_d1mm", 4, 1e-3, 400, stats);
  return 0;
}
