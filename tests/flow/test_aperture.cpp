// Aperture models: per fracture (the case keys), constant, CSV, lognormal, size-correlated; hydraulic rules.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "flow/flow.hpp"
#include "helpers.hpp"

using namespace talus;
using namespace talus::flow;

namespace {

std::vector<blocks::Fracture> discs(int n) {
  std::vector<blocks::Fracture> fr;
  for (int i = 0; i < n; ++i)
    fr.push_back(test::disc({5, 5, 0.5 + 9.0 * i / n}, 0.5 + 0.01 * (i % 100), Vec3::UnitZ(), 1e-4 * (1 + i % 3)));
  return test::with_ids(fr);
}

Network network(const std::vector<blocks::Fracture>& fr) {
  NetworkSettings s;
  s.remove_isolated = false;
  return build_network(fr, {0, 0, 0}, {10, 10, 10}, s, 0x3F);
}

}  // namespace

TEST(FlowAperture, FractureModelTakesEachFracturesKey) {
  const auto fr = discs(30);
  const Network net = network(fr);
  const Apertures a = assign_apertures(net, fr, ApertureSettings{}, 1);
  ASSERT_EQ(a.mechanical.size(), 30u);
  for (std::size_t i = 0; i < net.fractures.size(); ++i) {
    EXPECT_EQ(a.mechanical[i], fr[net.fractures[i].source].aperture);
    EXPECT_EQ(a.hydraulic[i], a.mechanical[i]);
  }
}

TEST(FlowAperture, ConstantCsvAndSize) {
  const auto fr = discs(30);
  const Network net = network(fr);
  ApertureSettings s;
  s.model = "constant";
  s.value = 3e-4;
  for (double b : assign_apertures(net, fr, s, 1).mechanical) EXPECT_EQ(b, 3e-4);
  s.model = "csv";
  s.rows = {{4, 7e-5, 2}, {9, 8e-5, 3}};
  const Apertures c = assign_apertures(net, fr, s, 1);
  for (std::size_t i = 0; i < net.fractures.size(); ++i) {
    const FractureId id = net.fractures[i].source;
    EXPECT_EQ(c.mechanical[i], id == 4 ? 7e-5 : id == 9 ? 8e-5 : fr[id].aperture);  // unlisted: case value
  }
  s.rows = {{30, 1e-4, 5}};
  try {
    assign_apertures(net, fr, s, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(std::string(e.what()).find("fracture 30 does not exist"), std::string::npos);
  }
  s.model = "size";
  s.coefficient = 2e-4;
  s.exponent = 0.7;
  const Apertures z = assign_apertures(net, fr, s, 1);
  for (std::size_t i = 0; i < net.fractures.size(); ++i)
    EXPECT_DOUBLE_EQ(z.mechanical[i], 2e-4 * std::pow(fr[net.fractures[i].source].radius, 0.7));
}

// 4000 draws: the sample mean and standard deviation match the asked ones within 5 % (standard error of
// the mean 0.8 %, of the sd about 2 % for this skew); reproducible with the seed.
TEST(FlowAperture, LognormalMomentsAndSeed) {
  const auto fr = discs(4000);
  const Network net = network(fr);
  ApertureSettings s;
  s.model = "lognormal";
  s.mean = 1e-4;
  s.sd = 5e-5;
  const Apertures a = assign_apertures(net, fr, s, 7);
  double m = 0, v = 0;
  for (double b : a.mechanical) m += b;
  m /= double(a.mechanical.size());
  for (double b : a.mechanical) v += (b - m) * (b - m);
  const double sd = std::sqrt(v / double(a.mechanical.size() - 1));
  EXPECT_NEAR(m / 1e-4, 1.0, 0.05);
  EXPECT_NEAR(sd / 5e-5, 1.0, 0.05);
  EXPECT_EQ(assign_apertures(net, fr, s, 7).mechanical, a.mechanical);
  EXPECT_NE(assign_apertures(net, fr, s, 8).mechanical, a.mechanical);
}

// Barton et al. (1985): b_h = b^2 / JRC^2.5 in micrometres: b = 200 um, JRC 5: 40000 / 55.9 = 715.5 um,
// above b, so b_h = b; b = 50 um, JRC 10: 2500 / 316.2 = 7.906 um. Factor: b_h = f b.
TEST(FlowAperture, HydraulicRules) {
  ApertureSettings s;
  s.hydraulic = "barton";
  s.jrc = 5.0;
  EXPECT_DOUBLE_EQ(hydraulic_aperture(200e-6, s), 200e-6);
  s.jrc = 10.0;
  EXPECT_NEAR(hydraulic_aperture(50e-6, s), 2500.0 / std::pow(10.0, 2.5) * 1e-6, 1e-18);
  s.hydraulic = "factor";
  s.factor = 0.3;
  EXPECT_DOUBLE_EQ(hydraulic_aperture(1e-4, s), 3e-5);
  // The cubic law takes the hydraulic aperture: Q scales with f^3.
  const auto fr = test::with_ids({test::plane({0, 1.3, 0}, Vec3::UnitY(), 1e-4)});
  FlowSettings f;
  f.solver = "cholmod";
  f.boundary = {{BoxFace::XMin, 1.0, std::nullopt}, {BoxFace::XMax, 0.0, std::nullopt}};
  const double q1 = run_flow(fr, {0, 0, 0}, {10, 4, 3}, f, 1).faces->inflow;
  f.aperture = s;
  EXPECT_NEAR(run_flow(fr, {0, 0, 0}, {10, 4, 3}, f, 1).faces->inflow / q1, 0.027, 1e-10);
}
