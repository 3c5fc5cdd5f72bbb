// Diagnosis of a case's relaxation (docs/contact.md, "Area weights"; docs/engine.md, "Limitation: masses
// with rock bridges"): cuts the case's model, relaxes it with the mechanics stage's contact settings
// (app::contact_settings) and [mechanics], but with the geometry update distance D [m], for S steps,
// prints the block with the largest unbalanced force and then, for K more steps, every sub-contact of
// that block (type, normal, area, overlap, force), so that a contact that flips or
// chatters can be seen. With PROBE_STATS=1 it prints instead, per step, the sub-contacts with a key that is
// new, and at the end the counts of residual and broken-bridge sub-contacts; with PROBE_DUMP=1, every
// sub-contact after S steps (to diff two runs).
//   engine_case_probe CASE D S [K]
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <tuple>

#include "app/stage.hpp"
#include "blocks/cutter.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "engine/scene.hpp"
#include "io/case.hpp"

using namespace talus;
using namespace talus::engine;

int main(int argc, char** argv) {
  if (argc < 4) return std::fprintf(stderr, "engine_case_probe CASE D S [K]\n"), 2;
  const io::Case c = io::load_case(argv[1]);
  const double d = std::atof(argv[2]);
  const long steps = std::atol(argv[3]), more = argc > 4 ? std::atol(argv[4]) : 5;
  const blocks::Model model = blocks::cut(c.model, c.seed);
  World w = build_world(model, c.rock, c.mechanics.gravity,
                        assign_boundary_conditions(model, c.model.domain, c.mechanics.boundary_conditions));
  ContactModelSettings cs = app::contact_settings(c, &model);
  cs.geometry_update_distance = d;
  ContactModel* contacts = install_contacts(w, cs);
  MechanicsSettings m = c.mechanics;
  m.max_steps = steps;
  const RunReport rep = run(w, m);
  if (std::getenv("PROBE_DUMP")) {
    // Every sub-contact after S steps (to diff two runs): key, type, normal, area, overlap, elastic energy.
    const SubContactArrays& s = contacts->sub_contacts();
    for (std::size_t i = 0; i < s.size(); ++i)
      std::printf("%3d-%3d %016llx type %d n (%+.9f %+.9f %+.9f) area %.6e overlap %+.6e margin %.3e elastic %.6e\n",
                  s.a[i], s.b[i], static_cast<unsigned long long>(s.feature[i]), static_cast<int>(s.type[i]),
                  s.normal[i].x(), s.normal[i].y(), s.normal[i].z(), s.area[i], s.overlap[i], s.normal_margin[i],
                  s.elastic[i]);
    return 0;
  }
  const World::UnbalancedRatios r = w.unbalanced_ratios();
  std::printf(
      "%ld steps, ratio max %.3e mean %.3e, worst block %d (|F| %.3e N, |T| %.3e N m, v %.3e m/s, w %.3e rad/s)\n",
      static_cast<long>(rep.steps), r.max, r.mean, r.worst, w.unbalanced_force(r.worst).norm(),
      w.unbalanced_torque(r.worst).norm(), w.velocity(r.worst).norm(), w.angular_velocity(r.worst).norm());
  const BodyId worst = r.worst;
  if (std::getenv("PROBE_STATS")) {
    // Per step: sub-contacts whose key (a, b, feature) was not there the step before, and how many of them
    // are closed; at the end: residual and broken-bridge states.
    using Key = std::tuple<int, int, std::uint64_t>;
    const auto keys = [&] {
      std::set<Key> k;
      const SubContactArrays& s = contacts->sub_contacts();
      for (std::size_t i = 0; i < s.size(); ++i) k.insert({s.a[i], s.b[i], s.feature[i]});
      return k;
    };
    std::set<Key> before = keys();
    for (long k = 0; k < more; ++k) {
      w.step(rep.dt);
      const SubContactArrays& s = contacts->sub_contacts();
      std::size_t fresh = 0, fresh_closed = 0;
      std::set<Key> now;
      for (std::size_t i = 0; i < s.size(); ++i) {
        const Key key{s.a[i], s.b[i], s.feature[i]};
        now.insert(key);
        if (!before.count(key)) ++fresh, fresh_closed += s.overlap[i] > 0;
      }
      std::printf("step +%ld: %zu sub-contacts, %zu new keys (%zu closed)\n", k + 1, s.size(), fresh, fresh_closed);
      before = std::move(now);
    }
    const SubContactArrays& s = contacts->sub_contacts();
    std::size_t residual = 0, broken = 0, closed = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      residual += (s.history[i].state & joints::kResidual) != 0;
      broken += (s.history[i].state & joints::kBrokenBridge) != 0;
      closed += s.overlap[i] > 0;
    }
    std::printf("end: %zu sub-contacts, %zu closed, %zu residual, %zu broken bridge\n", s.size(), closed, residual,
                broken);
    return 0;
  }
  for (long k = 0; k < more; ++k) {
    w.step(rep.dt);
    const SubContactArrays& s = contacts->sub_contacts();
    std::printf(
        "step +%ld: block %d F (%.3e %.3e %.3e) T (%.3e %.3e %.3e) v (%.3e %.3e %.3e) w (%.3e %.3e %.3e) m %.3e I "
        "(%.3e %.3e %.3e)\n",
        k + 1, worst, w.unbalanced_force(worst).x(), w.unbalanced_force(worst).y(), w.unbalanced_force(worst).z(),
        w.unbalanced_torque(worst).x(), w.unbalanced_torque(worst).y(), w.unbalanced_torque(worst).z(),
        w.velocity(worst).x(), w.velocity(worst).y(), w.velocity(worst).z(), w.angular_velocity(worst).x(),
        w.angular_velocity(worst).y(), w.angular_velocity(worst).z(), w.mass(worst), w.principal_inertia(worst).x(),
        w.principal_inertia(worst).y(), w.principal_inertia(worst).z());
    if (std::getenv("PROBE_QUIET")) continue;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.a[i] != worst && s.b[i] != worst) continue;
      std::printf(
          "  %3d-%3d %016llx type %d n (%+.6f %+.6f %+.6f) area %.3e overlap %+.3e f (%+.3e %+.3e %+.3e) ev %d margin "
          "%.2e\n",
          s.a[i], s.b[i], static_cast<unsigned long long>(s.feature[i]), static_cast<int>(s.type[i]), s.normal[i].x(),
          s.normal[i].y(), s.normal[i].z(), s.area[i], s.overlap[i], s.force[i].x(), s.force[i].y(), s.force[i].z(),
          s.events[i], s.normal_margin[i]);
    }
  }
}
