// PETSc KSP (CG + GAMG) behind LinearSolver (builds with TALUS_PETSC): the same tensor and face flows as
// CHOLMOD's direct solve on a network of discs and planes, within what the residual test allows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "flow/flow.hpp"
#include "helpers.hpp"

using namespace talus;
using namespace talus::flow;

namespace {

std::vector<blocks::Fracture> network() {
  return test::with_ids({test::plane({0, 2.1, 0}, Vec3(0.1, 1, 0.05).normalized(), 2e-4),
                         test::plane({0, 0, 1.7}, Vec3(0.05, -0.1, 1).normalized(), 1e-4),
                         test::plane({3.3, 0, 0}, Vec3(1, 0.2, 0.1).normalized(), 1.5e-4),
                         test::disc({5, 2, 2}, 2.5, Vec3(1, 1, 1).normalized(), 3e-4),
                         test::disc({2, 3, 1.5}, 1.8, Vec3(-1, 2, 0.5).normalized(), 2e-4)});
}

FlowRun run_with(const std::string& solver) {
  FlowSettings s;
  s.discretisation = "mesh";
  s.element_size = 0.3;
  s.solver = solver;
  s.tensor = true;
  s.tolerance = 1e-10;
  s.boundary = {{BoxFace::XMin, 3.0, std::nullopt}, {BoxFace::XMax, 1.0, std::nullopt}};
  return run_flow(network(), {0, 0, 0}, {8, 5, 4}, s, 1);
}

}  // namespace

// The unknowns' error is at most cond(A) times the relative residual 1e-10; fluxes are sums of
// transmissivity times head differences. Measured: 2e-11 relative on this network (docs/flow.md);
// 1e-7 leaves room for other GAMG coarsenings and stays far below any physical tolerance.
TEST(FlowPetsc, SameTensorAndFlowAsCholmod) {
  const FlowRun direct = run_with("cholmod"), ksp = run_with("petsc");
  std::printf("petsc against cholmod: tensor %.2e, inflow %.2e relative; %d iterations\n",
              (ksp.tensor->permeability - direct.tensor->permeability).norm() / direct.tensor->permeability.norm(),
              std::abs(ksp.faces->inflow / direct.faces->inflow - 1), ksp.faces->report.iterations);
  ASSERT_TRUE(direct.tensor && ksp.tensor && direct.faces && ksp.faces);
  EXPECT_EQ(ksp.solver, "petsc");
  const double scale = direct.tensor->permeability.norm();
  ASSERT_GT(scale, 0);
  EXPECT_LT((ksp.tensor->permeability - direct.tensor->permeability).norm() / scale, 1e-7);
  EXPECT_NEAR(ksp.faces->inflow / direct.faces->inflow, 1.0, 1e-7);
  EXPECT_LT(ksp.faces->balance_error, 1e-8);
  EXPECT_GT(ksp.faces->report.iterations, 0);
  EXPECT_LE(ksp.faces->report.residual, 1e-9);
}

// An iteration cap too small to converge is a NumericalError naming the solver, not a silent answer.
TEST(FlowPetsc, NonConvergenceIsReported) {
  FlowSettings s;
  s.discretisation = "mesh";
  s.element_size = 0.3;
  s.solver = "petsc";
  s.tolerance = 1e-14;
  s.max_iterations = 1;
  s.boundary = {{BoxFace::XMin, 3.0, std::nullopt}, {BoxFace::XMax, 1.0, std::nullopt}};
  try {
    (void)run_flow(network(), {0, 0, 0}, {8, 5, 4}, s, 1);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("PETSc KSP"), std::string::npos) << e.what();
  }
}
