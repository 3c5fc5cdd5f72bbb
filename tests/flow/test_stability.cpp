// Stability: where each discretisation and solver fails and how the failure is reported.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "flow/flow.hpp"
#include "helpers.hpp"

using namespace talus;
using namespace talus::flow;
using test::polygon_fracture;
using test::with_ids;

namespace {

// Strong horizontal fracture A (z = 5, x in [0, 6]) from x-, strong vertical B (x = 5), weak horizontal C
// (z = 3, x in [4, 10]) to x+. With T_C << T_A, T_B the head in A and B is h_in and
// Q = T_C W dh / L with W = 10 (box width), L = 5 (trace at x = 5 to the face x = 10).
std::vector<blocks::Fracture> series(double b_strong, double b_weak) {
  return with_ids({polygon_fracture({{0, 0, 5}, {6, 0, 5}, {6, 10, 5}, {0, 10, 5}}, b_strong),
                   polygon_fracture({{5, 0, 0}, {5, 10, 0}, {5, 10, 10}, {5, 0, 10}}, b_strong),
                   polygon_fracture({{4, 0, 3}, {10, 0, 3}, {10, 10, 3}, {4, 10, 3}}, b_weak)});
}

FlowSettings faces(const std::string& solver) {
  FlowSettings s;
  s.solver = solver;
  s.element_size = 1.0;
  s.boundary = {{BoxFace::XMin, 1.0, std::nullopt}, {BoxFace::XMax, 0.0, std::nullopt}};
  return s;
}

}  // namespace

// Aperture contrast. In series, Q = T_C W / L up to the strong fractures' own share (ratio^-3). The
// heads are doubles: with a contrast r in aperture the head drop across the strong fractures is r^-3 of
// the total, and the reactions at the strong inflow face, differences of heads, lose it to round-off. Up
// to r = 1e2 (T ratio 1e6) both solvers agree and balance to 1e-7; at r = 1e3 the balance error is
// ~1e-5: a warning; at r = 1e6 (T ratio 1e18) the inflow is noise: a NumericalError naming the mass
// balance, for CG and CHOLMOD alike, never a silent field.
TEST(FlowStability, ApertureContrast) {
  const Fluid fl;
  for (const char* solver : {"cg", "cholmod"}) {
    const FlowRun a = run_flow(series(1e-3, 1e-5), {0, 0, 0}, {10, 10, 10}, faces(solver), 1);
    EXPECT_NEAR(a.faces->outflow / (transmissivity(1e-5, fl) * 10.0 / 5.0), 1.0, 1e-5);
    EXPECT_LT(a.faces->balance_error, 1e-7);
    EXPECT_TRUE(a.warnings.empty());
    const FlowRun b = run_flow(series(1e-3, 1e-6), {0, 0, 0}, {10, 10, 10}, faces(solver), 1);
    ASSERT_FALSE(b.warnings.empty()) << solver;
    EXPECT_NE(b.warnings.back().find("mass balance"), std::string::npos) << b.warnings.back();
    EXPECT_NEAR(b.faces->outflow / (transmissivity(1e-6, fl) * 10.0 / 5.0), 1.0, 1e-5);
    try {
      run_flow(series(1e-3, 1e-9), {0, 0, 0}, {10, 10, 10}, faces(solver), 1);
      FAIL() << solver << ": a contrast of 1e6 returned a field";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("mass balance"), std::string::npos) << e.what();
    }
  }
}

// A fracture crossed by many traces at grazing angles: the mesh keeps every trace as edges, so its
// triangles have the traces' angles. Reported (minimum angle, warning naming the fracture); CG and
// CHOLMOD agree on it. (On this small fracture CG needs no more iterations than at 60 degrees; on DFN
// meshes with angles down to 0.008 degrees it needs 600-900, docs/performance/flow.md.)
TEST(FlowStability, GrazingTracesAreReported) {
  auto crossed = [](double angle_deg) {
    std::vector<blocks::Fracture> fr = {polygon_fracture({{0, 0, 5}, {10, 0, 5}, {10, 10, 5}, {0, 10, 5}})};
    const double a = deg2rad(angle_deg);
    for (int k = 0; k < 8; ++k) {  // vertical planes through (x_k, 5) at angles +-a to the x axis
      const double x0 = 1.0 + k, s = (k % 2 ? 1 : -1) * std::tan(a) * 4.0;
      fr.push_back(
          polygon_fracture({{x0 - 4, 5 - s, 0}, {x0 + 4, 5 + s, 0}, {x0 + 4, 5 + s, 10}, {x0 - 4, 5 - s, 10}}));
    }
    return with_ids(fr);
  };
  FlowSettings s = faces("cg");
  s.element_size = 0.5;
  const FlowRun grazing = run_flow(crossed(0.5), {0, 0, 0}, {10, 10, 10}, s, 1);
  EXPECT_LT(grazing.disc.min_angle_deg, 1.0);
  ASSERT_FALSE(grazing.warnings.empty());
  EXPECT_NE(grazing.warnings[0].find("grazing"), std::string::npos) << grazing.warnings[0];
  EXPECT_LT(grazing.faces->balance_error, 1e-9);
  const FlowRun steep = run_flow(crossed(60.0), {0, 0, 0}, {10, 10, 10}, s, 1);
  EXPECT_GT(steep.disc.min_angle_deg, 5.0);
  EXPECT_TRUE(steep.warnings.empty());
  s.solver = "cholmod";
  const FlowRun direct = run_flow(crossed(0.5), {0, 0, 0}, {10, 10, 10}, s, 1);
  EXPECT_NEAR(direct.faces->inflow / grazing.faces->inflow, 1.0, 1e-8);
}
