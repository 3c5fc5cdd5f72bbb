// Cubic law on one fracture, both discretisations; re-solve with new apertures; singular systems.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "flow/flow.hpp"
#include "helpers.hpp"

using namespace talus;
using namespace talus::flow;
using test::plane;
using test::with_ids;

namespace {

FlowSettings two_faces(const std::string& method, const std::string& solver) {
  FlowSettings s;
  s.discretisation = method;
  s.solver = solver;
  s.element_size = 0.7;
  s.boundary = {{BoxFace::XMin, 3.0, std::nullopt}, {BoxFace::XMax, 1.0, std::nullopt}};
  return s;
}

}  // namespace

// One vertical fracture y = 1.3 across a 10 x 4 x 3 box, head 3 m at x-, 1 m at x+:
// Q = rho g b^3 W dh / (12 mu L), W = 3 m (height), L = 10 m. The exact head is linear, which P1 and
// the two-node graph represent exactly, so only round-off remains: 1e-10 relative.
TEST(FlowCubicLaw, OneFractureBothDiscretisationsAndSolvers) {
  const auto fr = with_ids({plane({0, 1.3, 0}, Vec3::UnitY(), 2e-4)});
  const double b = 2e-4, W = 3.0, L = 10.0, dh = 2.0;
  const Fluid fl;
  const double exact = fl.rho_g() * b * b * b * W * dh / (12 * fl.viscosity * L);
  for (const char* method : {"mesh", "graph"})
    for (const char* solver : {"cg", "cholmod"}) {
      const FlowRun r = run_flow(fr, {0, 0, 0}, {10, 4, 3}, two_faces(method, solver), 1);
      ASSERT_TRUE(r.faces);
      EXPECT_NEAR(r.faces->inflow / exact, 1.0, 1e-10) << method << " " << solver;
      EXPECT_NEAR(r.faces->outflow / exact, 1.0, 1e-10) << method << " " << solver;
      EXPECT_LT(r.faces->balance_error, 1e-10);
      EXPECT_NEAR(r.face_inflow[0] / exact, 1.0, 1e-10);
      EXPECT_EQ(r.solver, solver);
    }
}

// Pressure boundary conditions: head = p / (rho g) + z; a horizontal fracture at z = 1 with 2e4 Pa
// against 0: dh = 2e4 / (rho g).
TEST(FlowCubicLaw, PressureForm) {
  const auto fr = with_ids({plane({0, 0, 1}, Vec3::UnitZ(), 1e-4)});
  FlowSettings s = two_faces("mesh", "cholmod");
  s.boundary = {{BoxFace::XMin, std::nullopt, 2e4}, {BoxFace::XMax, std::nullopt, 0.0}};
  const FlowRun r = run_flow(fr, {0, 0, 0}, {5, 2, 2}, s, 1);
  const Fluid fl;
  const double b = 1e-4;
  const double exact = b * b * b * 2.0 * 2e4 / (12 * fl.viscosity * 5.0);  // Q = b^3 W dp / (12 mu L)
  EXPECT_NEAR(r.faces->inflow / exact, 1.0, 1e-10);
}

// New apertures on the same system: only values are refilled; Q scales with b^3.
TEST(FlowSystem, ResolveWithNewApertures) {
  const auto fr = with_ids({plane({0, 1.3, 0}, Vec3::UnitY(), 1e-4)});
  const FlowSettings s = two_faces("mesh", "cholmod");
  const FlowRun r = run_flow(fr, {0, 0, 0}, {10, 4, 3}, s, 1);
  FlowSystem sys(r.disc, r.boundary.fixed, make_solver("cholmod", 1e-12, 0));
  sys.set_transmissivity(r.transmissivity);
  const double q1 = sys.solve(r.boundary.head).inflow;
  std::vector<double> t2 = r.transmissivity;
  for (double& t : t2) t *= 8.0;  // b doubled
  sys.set_transmissivity(t2);
  EXPECT_NEAR(sys.solve(r.boundary.head).inflow / q1, 8.0, 1e-10);
  EXPECT_NEAR(q1 / r.faces->inflow, 1.0, 1e-12);
}

// A zero-transmissivity fracture between two conductive ones floats: detected before the solve, with its id.
TEST(FlowSystem, SingularSystemNamesTheFractures) {
  // Two fractures, each touching one face, joined by a third in the middle with zero aperture.
  const auto fr = with_ids({test::polygon_fracture({{0, 1, 0}, {4, 1, 0}, {4, 1, 2}, {0, 1, 2}}),
                            test::polygon_fracture({{6, 1, 0}, {10, 1, 0}, {10, 1, 2}, {6, 1, 2}}),
                            test::polygon_fracture({{3, 0, 1}, {7, 0, 1}, {7, 2, 1}, {3, 2, 1}})});
  FlowSettings s = two_faces("mesh", "cg");
  s.aperture.model = "csv";
  s.aperture.rows = {{2, 0.0, 2}};
  const Network net = build_network(fr, {0, 0, 0}, {10, 2, 2}, s.network, condition_faces(s));
  ASSERT_EQ(net.fractures.size(), 3u);
  ASSERT_EQ(net.intersections(), 2);
  const Apertures a = assign_apertures(net, fr, s.aperture, 1);
  const Discretisation d = build_mesh(net, 0.5);
  const Boundary b = face_boundary(d, s.boundary, 9810);
  FlowSystem sys(d, b.fixed, make_solver("cg", 1e-12, 0));
  try {
    sys.set_transmissivity(element_transmissivity(d, a.hydraulic, Fluid{}));
    FAIL() << "expected a singular-system error";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fractures 2"), std::string::npos) << e.what();
  }
}
