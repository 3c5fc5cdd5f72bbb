// Sliding against toppling of a block on an inclined plane: the four regimes of the Hoek & Bray chart.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/engine_scenes.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

namespace {

enum class Mode { Stable, Sliding, Toppling, SlidingToppling };
const char* name(Mode m) {
  switch (m) {
    case Mode::Stable: return "stable";
    case Mode::Sliding: return "sliding";
    case Mode::Toppling: return "toppling";
    default: return "sliding+toppling";
  }
}

/// Classifies the motion of a b x h block released on a slope, run for `time` seconds.
/// Toppling: the block turns by more than 5 deg at some time (elastic rocking is ~1e-4 deg).
/// Sliding: it still moves down the slope at more than 0.3 m/s at the end. A block that only topples
/// falls onto its long face and stops (psi < phi); a sliding one keeps accelerating at
/// g (sin psi - cos psi tan phi) >= 1.2 m/s^2 for the cases below, i.e. > 1.5 m/s after 1.5 s.
/// Judging sliding at the end rather than at the onset matters for sliding+toppling: a tall block first
/// pivots on its down-slope edge without slipping (the friction its rotation demands at the pivot starts
/// at about tan(psi)/4 of the normal force) and slides once it has tipped over.
Mode simulate(double ratio, double psi, double phi, double time) {
  const double h = 1.0, b = ratio * h;
  SlopeScene s = slope_scene(psi, phi, b, h);
  CriticalStep crit;
  const MechanicsSettings m = dynamic_run(time);
  const double dt = choose_time_step(s.world, m, crit);
  s.world.set_damping(m.damping, m.local_damping);
  double max_rotation = 0.0;
  while (s.world.time() < time) {
    s.world.step(dt);
    max_rotation = std::max(max_rotation, s.world.rotation_angle(s.block));
  }
  const bool slides = s.world.velocity(s.block).dot(s.down_slope) > 0.3;
  const bool topples = max_rotation > deg2rad(5.0);
  return slides ? (topples ? Mode::SlidingToppling : Mode::Sliding) : (topples ? Mode::Toppling : Mode::Stable);
}

}  // namespace

TEST(SlidingToppling, TwentyCasesFollowTheCriteria) {
  // Criteria (Hoek & Bray, Rock Slope Engineering, block on an inclined plane): slides iff psi > phi,
  // topples iff b/h < tan psi. Each case sits at least 7 deg from psi = phi and 30 % from the toppling
  // boundary so that 1.5 s is enough for the motion to pass the thresholds of simulate().
  // The chart's toppling boundary b/h = tan psi is that of a block at rest. A block that slides has the
  // Coulomb force N tan phi at its base; moment balance about the centroid puts the normal resultant at
  // (h/2) tan phi from the centre line, so a sliding block topples iff b/h < tan phi (< tan psi). The
  // sliding+toppling cases therefore take b/h = 0.6 tan phi, where both statements agree, and the band
  // tan phi < b/h < tan psi is checked separately below.
  struct Case {
    double ratio, psi, phi;
  };
  std::vector<Case> cases;
  auto add = [&](double psi, double phi, double factor) {
    const bool slides = psi > phi;
    const double tan_limit = std::tan(deg2rad(slides && factor < 1 ? phi : psi));
    cases.push_back({factor * tan_limit, psi, phi});
  };
  for (double psi : {20.0, 30.0, 40.0})
    for (double dphi : {-10.0, 10.0})
      for (double r : {0.6, 1.6}) add(psi, psi + dphi, r);
  for (double psi : {25.0, 35.0})
    for (double dphi : {-7.0, 7.0})
      for (double r : {0.7, 1.4}) add(psi, psi + dphi, r);
  ASSERT_GE(cases.size(), 20u);
  int count[4] = {0, 0, 0, 0};
  for (const Case& c : cases) {
    const bool slides = c.psi > c.phi, topples = c.ratio < std::tan(deg2rad(c.psi));
    const Mode expected =
        slides ? (topples ? Mode::SlidingToppling : Mode::Sliding) : (topples ? Mode::Toppling : Mode::Stable);
    const Mode got = simulate(c.ratio, c.psi, c.phi, 1.5);
    ++count[static_cast<int>(expected)];
    EXPECT_EQ(name(got), std::string(name(expected))) << "b/h " << c.ratio << " psi " << c.psi << " phi " << c.phi;
  }
  for (int k = 0; k < 4; ++k) EXPECT_GE(count[k], 4) << "regime " << k << " under-represented";
}

TEST(SlidingToppling, SlidingBlockBetweenTanPhiAndTanPsiSlidesWithoutToppling) {
  // psi = 35, phi = 25: tan phi = 0.466 < b/h = 0.6 < tan psi = 0.700. At rest the block would topple,
  // but it slides, and while sliding the moment balance keeps it upright (see above).
  EXPECT_EQ(std::string(name(simulate(0.6, 35.0, 25.0, 1.5))), "sliding");
}
