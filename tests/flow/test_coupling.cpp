// Apertures from the mechanics (flow/block_faces.hpp, flow/coupling.hpp): the face map of a cut model covers
// every element of its network, the area-weighted rule of a face pair over its sub-contacts, the aperture rule
// b = max(b_res, b0 - closure + dilation), Barton's hydraulic aperture, and the permeability of parallel joints
// k = n b^3 / (12 H) from the apertures the rule gives, to round-off.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/cutter.hpp"
#include "flow/aperture.hpp"
#include "flow/block_faces.hpp"
#include "flow/coupling.hpp"
#include "flow/flow.hpp"

using namespace talus;
using namespace talus::flow;

namespace {

/// A box [0, L] x [0, L] x [0, H] cut by planes normal to z at z = s/2, 3s/2, ... (n = H / s planes).
blocks::Model layered_box(double L, double H, double s, double b0) {
  blocks::ModelSettings m;
  m.domain.min = Vec3::Zero();
  m.domain.max = Vec3(L, L, H);
  blocks::JointSetSettings j;
  j.dip = 0.0;
  j.spacing = s;
  j.origin = Vec3(0, 0, 0.5 * s);
  j.aperture = b0;
  m.joint_sets.push_back(j);
  return blocks::cut(m, 1);
}

FlowSettings tensor_settings(const std::string& method) {
  FlowSettings s;
  s.discretisation = method;
  s.tensor = true;
  s.element_size = 0.5;
  s.solver = "cholmod";
  return s;
}

}  // namespace

// Closures 1e-5 and 2e-5 m on areas 1 and 3 m^2: 1.75e-5 m; without areas the plain mean 1.5e-5 m.
TEST(CouplingPairState, AreaWeightedOverSubContacts) {
  const std::vector<SubContactState> s = {{1.0, 1e-5, 2e-6, false}, {3.0, 2e-5, 0.0, true}};
  const PairState p = pair_state(s, 0.0, 0.0);
  EXPECT_NEAR(p.closure, 1.75e-5, 1e-20);
  EXPECT_NEAR(p.dilation, 0.5e-6, 1e-21);
  EXPECT_EQ(p.sub_contacts, 2);
  EXPECT_EQ(p.slipping, 1);
  const std::vector<SubContactState> no_area = {{0.0, 1e-5, 0.0, false}, {0.0, 2e-5, 0.0, false}};
  EXPECT_NEAR(pair_state(no_area, 0.0, 0.0).closure, 1.5e-5, 1e-20);
}

// An open joint (no sub-contact) keeps b0 plus its opening: closure = in-situ closure - opening.
TEST(CouplingPairState, OpenJointKeepsItsOpening) {
  const PairState p = pair_state({}, 3e-5, 1e-5);
  EXPECT_DOUBLE_EQ(p.closure, -2e-5);
  EXPECT_EQ(p.sub_contacts, 0);
}

// A 2 x 2 x 2 m box cut at z = 1: one face pair of 4 m^2, on the open part entirely; every element of both
// discretisations lies on it, its weights summing to its extent (round-off).
TEST(CouplingFaceMap, CutBoxCoversEveryElement) {
  const blocks::Model model = layered_box(2.0, 2.0, 2.0, 1e-4);
  ASSERT_EQ(model.blocks.size(), 2u);
  for (const char* method : {"mesh", "graph"}) {
    const FlowSettings s = tensor_settings(method);
    const FlowGeometry g = build_flow_geometry(model.fractures, Vec3::Zero(), Vec3(2, 2, 2), s, 1);
    const FaceMap map = build_face_map(model, g.network, g.disc);
    ASSERT_EQ(map.pairs.size(), 1u) << method;
    EXPECT_NEAR(map.pairs[0].area, 4.0, 1e-12) << method;
    EXPECT_NEAR(map.pairs[0].open_area, 4.0, 1e-12) << method;
    EXPECT_NEAR(map.pairs[0].normal.z(), 1.0, 1e-15) << method;
    EXPECT_EQ(map.unmatched, 0) << method;
    ASSERT_GT(g.disc.elements(), 0u);
    for (std::size_t e = 0; e < g.disc.elements(); ++e) {
      double w = 0;
      for (int k = map.begin[e]; k < map.begin[e + 1]; ++k) w += map.weight[std::size_t(k)];
      EXPECT_NEAR(w, map.extent[e], 1e-12 * std::max(1.0, map.extent[e])) << method << " element " << e;
    }
  }
}

// b = b0 - closure + dilation on every element; below b_res it is held there and counted with its fracture.
TEST(CouplingApertures, RuleAndResidual) {
  const blocks::Model model = layered_box(2.0, 2.0, 2.0, 1e-4);
  const FlowGeometry g = build_flow_geometry(model.fractures, Vec3::Zero(), Vec3(2, 2, 2), tensor_settings("mesh"), 1);
  const FaceMap map = build_face_map(model, g.network, g.disc);
  ApertureSettings a;
  const std::vector<PairState> closed = {{3e-5, 1e-5, 4, 0}};
  const ElementApertures b = element_apertures(map, g.disc, closed, g.apertures.mechanical, 1e-6, a);
  ASSERT_EQ(b.mechanical.size(), g.disc.elements());
  for (std::size_t e = 0; e < b.mechanical.size(); ++e) {
    EXPECT_NEAR(b.mechanical[e], 8e-5, 1e-18);
    EXPECT_EQ(b.hydraulic[e], b.mechanical[e]);
  }
  EXPECT_EQ(b.at_residual, 0);
  const std::vector<PairState> shut = {{1.5e-4, 0.0, 4, 0}};
  const ElementApertures r = element_apertures(map, g.disc, shut, g.apertures.mechanical, 1e-6, a);
  EXPECT_EQ(r.at_residual, long(g.disc.elements()));
  EXPECT_NEAR(r.residual_excess, 5.1e-5, 1e-18);
  ASSERT_EQ(r.residual_fractures.size(), 1u);
  EXPECT_EQ(r.residual_fractures[0], model.fractures[0].id);
  for (double x : r.mechanical) EXPECT_EQ(x, 1e-6);
}

// Barton, Bandis & Bakhtar (1985): e = E^2 / JRC^2.5 in micrometres. E = 80 um, JRC 10: e = 6400 / 316.23 =
// 20.239 um, by hand; with JRC 5 (e = 114.5 um > E) it is capped at E.
TEST(CouplingApertures, BartonHydraulicAperture) {
  const blocks::Model model = layered_box(2.0, 2.0, 2.0, 1e-4);
  const FlowGeometry g = build_flow_geometry(model.fractures, Vec3::Zero(), Vec3(2, 2, 2), tensor_settings("mesh"), 1);
  const FaceMap map = build_face_map(model, g.network, g.disc);
  ApertureSettings a;
  a.hydraulic = "barton";
  a.jrc = 10.0;
  const std::vector<PairState> p = {{2e-5, 0.0, 4, 0}};
  const ElementApertures b = element_apertures(map, g.disc, p, g.apertures.mechanical, 1e-6, a);
  for (double e : b.hydraulic) EXPECT_NEAR(e, 20.239e-6, 1e-9);
  a.jrc = 5.0;
  const ElementApertures c = element_apertures(map, g.disc, p, g.apertures.mechanical, 1e-6, a);
  for (double e : c.hydraulic) EXPECT_NEAR(e, 8e-5, 1e-18);
}

// Four joints normal to z, spacing 1 m in a 4 m box, each closed by 2e-5 m: b = 8e-5 m and
// k_xx = k_yy = n b^3 / (12 H) = 4 (8e-5)^3 / 48 = 4.2667e-14 m^2, k_zz = 0. P1 reproduces a linear head
// exactly, so the tolerance is round-off (1e-9 relative). (The graph model's pipes are not Snow-exact:
// tests/flow/test_verification.cpp bounds them; their apertures are checked in CutBoxCoversEveryElement.)
TEST(CouplingApertures, ParallelJointsPermeability) {
  const blocks::Model model = layered_box(4.0, 4.0, 1.0, 1e-4);
  ASSERT_EQ(model.fractures.size(), 4u);
  for (const char* method : {"mesh"}) {
    FlowSettings s = tensor_settings(method);
    s.element_size = 1.0;
    const FlowGeometry g = build_flow_geometry(model.fractures, Vec3::Zero(), Vec3(4, 4, 4), s, 1);
    const FaceMap map = build_face_map(model, g.network, g.disc);
    ASSERT_EQ(map.pairs.size(), 4u) << method;
    const std::vector<PairState> p(4, PairState{2e-5, 0.0, 4, 0});
    const ElementApertures b = element_apertures(map, g.disc, p, g.apertures.mechanical, 1e-6, s.aperture);
    const Fluid fluid{s.viscosity, s.density, s.gravity};
    TensorSolver tensor(g.disc, g.network, g.solver, s.tolerance, s.max_iterations);
    const PermeabilityTensor k = tensor.solve(element_transmissivity(b.hydraulic, fluid), fluid);
    const double expected = 4 * std::pow(8e-5, 3) / 48.0;
    EXPECT_NEAR(k.symmetric(0, 0) / expected, 1.0, 1e-9) << method;
    EXPECT_NEAR(k.symmetric(1, 1) / expected, 1.0, 1e-9) << method;
    EXPECT_NEAR(k.symmetric(2, 2) / expected, 0.0, 1e-9) << method;
    // The same solver again with other apertures refactorises numerically only.
    const std::vector<PairState> q(4, PairState{0.0, 0.0, 4, 0});
    const ElementApertures b0 = element_apertures(map, g.disc, q, g.apertures.mechanical, 1e-6, s.aperture);
    const PermeabilityTensor k0 = tensor.solve(element_transmissivity(b0.hydraulic, fluid), fluid);
    EXPECT_NEAR(k0.symmetric(0, 0) / (4 * 1e-12 / 48.0), 1.0, 1e-9) << method;
    EXPECT_EQ(tensor.system().factorisations(), 2) << method;
  }
}
