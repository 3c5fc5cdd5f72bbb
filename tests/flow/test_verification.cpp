// Verification: Snow's tensor for persistent sets (also rotated), mass balance and tensor symmetry on
// random networks, and the graph model against the mesh model.
#include <gtest/gtest.h>

#include "core/orientation.hpp"
#include "core/rng.hpp"
#include "flow/flow.hpp"
#include "helpers.hpp"

using namespace talus;
using namespace talus::flow;
using test::with_ids;

namespace {

struct Set {
  Vec3 normal;
  double spacing, aperture;
};

std::vector<blocks::Fracture> persistent_sets(const std::vector<Set>& sets, const Vec3& lo, const Vec3& hi) {
  std::vector<blocks::Fracture> fr;
  const Vec3 c = 0.5 * (lo + hi);
  const double R = (hi - lo).norm();
  for (const Set& s : sets) {
    const Vec3 n = s.normal.normalized();
    for (double d = -R + 0.5 * s.spacing; d < R; d += s.spacing)
      fr.push_back(test::plane(c + (d + 0.013) * n, n, s.aperture));
  }
  return with_ids(fr);
}

FlowSettings tensor_settings(const std::string& method, double h) {
  FlowSettings s;
  s.discretisation = method;
  s.tensor = true;
  s.element_size = h;
  s.solver = "cholmod";
  return s;
}

/// Snow (1969): k = sum over fractures of b^3 / 12 (A_f / V) (I - n n^T); with the area of each
/// fracture inside the box, sum A_f / V is the set's P32 in the box (1/s far from the box edges).
Mat3 snow(const Network& net, const Apertures& a) {
  Mat3 k = Mat3::Zero();
  const double V = (net.hi - net.lo).prod();
  for (std::size_t i = 0; i < net.fractures.size(); ++i) {
    const Vec3 n = net.fractures[i].normal;
    const double b = a.hydraulic[i];
    k += b * b * b / 12.0 * net.fractures[i].area / V * (Mat3::Identity() - n * n.transpose());
  }
  return k;
}

}  // namespace

// One set normal to z, spacing 1, aperture 1e-4, planes at z = 0.5, 1.5, ...: k = b^3 / (12 s) in x and y,
// 0 along z. The head is linear in every plane, which P1 reproduces: round-off only (1e-10 relative).
TEST(FlowSnow, OneSetAxisAligned) {
  std::vector<blocks::Fracture> fr;
  for (int i = 0; i < 4; ++i) fr.push_back(test::plane({0, 0, 0.5 + i}, Vec3::UnitZ(), 1e-4));
  const FlowRun r = run_flow(with_ids(fr), {0, 0, 0}, {3, 2, 4}, tensor_settings("mesh", 0.6), 1);
  const double k = 1e-12 / 12.0;  // b^3 / (12 s)
  const Mat3& K = r.tensor->permeability;
  EXPECT_NEAR(K(0, 0) / k, 1.0, 1e-10);
  EXPECT_NEAR(K(1, 1) / k, 1.0, 1e-10);
  EXPECT_NEAR(K(2, 2) / k, 0.0, 1e-10);
  EXPECT_NEAR(K(0, 1) / k, 0.0, 1e-10);
  EXPECT_LT(r.tensor->asymmetry, 1e-10);
  EXPECT_LT(r.tensor->balance_error, 1e-10);
}

// Three sets of different orientations, spacings and apertures, in general position (planes crossing
// at angles), then the whole set geometry rotated: the mesh tensor equals Snow's sum to 1e-9 relative
// (the linear head is exact on every plane and continuous across the traces), and the nominal
// sum b^3 / (12 s) (I - n n^T) within 3 % (the boundary deficit of the planes' areas, O(s / L)).
TEST(FlowSnow, ThreeSetsAndRotated) {
  const std::vector<Set> sets = {{normal_from_dip(30, 40), 1.1, 1e-4},
                                 {normal_from_dip(75, 160), 1.7, 2e-4},
                                 {normal_from_dip(60, 290), 1.3, 5e-5}};
  for (double angle : {0.0, 0.7}) {
    const Eigen::AngleAxisd rot(angle, Vec3(1, 2, 3).normalized());
    std::vector<Set> s = sets;
    for (Set& x : s) x.normal = rot * x.normal;
    const Vec3 lo(0, 0, 0), hi(6, 6, 6);
    const FlowRun r = run_flow(persistent_sets(s, lo, hi), lo, hi, tensor_settings("mesh", 0.45), 1);
    const Mat3 exact = snow(r.network, r.apertures);
    EXPECT_LT((r.tensor->permeability - exact).norm() / exact.norm(), 1e-9) << "rotation " << angle;
    EXPECT_LT(r.tensor->asymmetry, 1e-10);
    Mat3 nominal = Mat3::Zero();
    for (const Set& x : s)
      nominal += std::pow(x.aperture, 3) / (12 * x.spacing) * (Mat3::Identity() - x.normal * x.normal.transpose());
    EXPECT_LT((r.tensor->symmetric - nominal).norm() / nominal.norm(), 0.03) << "rotation " << angle;
    EXPECT_EQ(r.disc.steiner_nodes, 0);
  }
}

namespace {

std::vector<blocks::Fracture> random_discs(int count, std::uint64_t seed, double rmin, double rmax) {
  Rng rng(seed);
  std::vector<blocks::Fracture> fr;
  for (int i = 0; i < count; ++i)
    fr.push_back(test::disc({rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10)}, rng.uniform(rmin, rmax),
                            rng.unit_vector(), rng.uniform(5e-5, 2e-4)));
  return with_ids(fr);
}

}  // namespace

// Mass balance: inflow = outflow to 1e-10 of the inflow on random networks, both discretisations, both
// solvers (CG to a 1e-13 relative residual); the tensor is symmetric (the discrete K_kl is a bilinear
// form in the two gradients): to 1e-10 with CHOLMOD, to 1e-8 with CG, whose solution error (residual
// 1e-13 times a condition number of 1e4-1e5 on these meshes) enters the asymmetry (3.9e-10 measured in
// the clang build).
TEST(FlowBalance, RandomNetworksBothDiscretisations) {
  for (std::uint64_t seed : {3u, 4u})
    for (const char* method : {"mesh", "graph"})
      for (const char* solver : {"cg", "cholmod"}) {
        FlowSettings s = tensor_settings(method, 0.5);
        s.solver = solver;
        s.tolerance = 1e-13;
        s.boundary = {{BoxFace::XMin, 10.0, std::nullopt}, {BoxFace::XMax, 0.0, std::nullopt}};
        const FlowRun r = run_flow(random_discs(120, seed, 1.0, 3.0), {0, 0, 0}, {10, 10, 10}, s, 1);
        ASSERT_GT(r.faces->inflow, 0) << "the test networks percolate";
        EXPECT_LT(r.faces->balance_error, 1e-10) << method << " " << solver;
        EXPECT_NEAR(r.face_inflow[0] / r.faces->inflow, 1.0, 1e-10);
        EXPECT_LT(r.tensor->asymmetry, std::string(solver) == "cg" ? 1e-8 : 1e-10) << method << " " << solver;
        EXPECT_LT(r.tensor->balance_error, 1e-10);
        EXPECT_GT(r.network.fractures.size(), 60u);
      }
}

// Removing the dead ends keeps the network connected and the flow nearly the same, with fewer unknowns.
// Not exactly the same in either model: in the mesh a dead-end fracture joined along a trace segment
// carries the flow that the head drop along the trace drives through it (measured 1.5e-4; bound 5e-3);
// in the graph the removed trace nodes leave the Delaunay pipes of their neighbouring fractures to be
// triangulated anew, which changes more pipes than the removed ones (measured 1.4e-3 in the GCC build,
// 2.0e-2 in the clang build; bound 5e-2).
TEST(FlowBalance, DeadEndRemoval) {
  const auto fr = random_discs(120, 3, 1.0, 3.0);
  for (const char* method : {"graph", "mesh"}) {
    FlowSettings s = tensor_settings(method, 0.5);
    s.tensor = false;
    s.boundary = {{BoxFace::XMin, 10.0, std::nullopt}, {BoxFace::XMax, 0.0, std::nullopt}};
    const FlowRun all = run_flow(fr, {0, 0, 0}, {10, 10, 10}, s, 1);
    s.network.remove_dead_ends = true;
    const FlowRun pruned = run_flow(fr, {0, 0, 0}, {10, 10, 10}, s, 1);
    EXPECT_GT(pruned.network.stats.dead_ends_removed, 2);
    EXPECT_LT(pruned.disc.nodes(), all.disc.nodes());
    const double change = std::abs(pruned.faces->inflow / all.faces->inflow - 1.0);
    EXPECT_GT(all.faces->inflow, 0);
    EXPECT_LT(change, std::string(method) == "graph" ? 5e-2 : 5e-3) << method;
  }
}
