// Network builder: traces, stated rules for near-degenerate geometry, clusters against brute force.
#include <gtest/gtest.h>

#include <functional>

#include "core/rng.hpp"
#include "flow/flow.hpp"
#include "helpers.hpp"

using namespace talus;
using namespace talus::flow;
using test::polygon_fracture;
using test::with_ids;

namespace {

const Vec3 kLo(0, 0, 0), kHi(10, 10, 10);

Network build(const std::vector<blocks::Fracture>& fr, bool remove_isolated = false) {
  NetworkSettings s;
  s.remove_isolated = remove_isolated;
  return build_network(with_ids(fr), kLo, kHi, s, 0x3F);
}

// Square in the plane x = c (or y, z) with corners lo..hi in the other two coordinates.
blocks::Fracture square(int axis, double c, double a0, double a1, double b0, double b1) {
  auto pt = [&](double a, double b) {
    Vec3 p;
    p[axis] = c, p[(axis + 1) % 3] = a, p[(axis + 2) % 3] = b;
    return p;
  };
  return polygon_fracture({pt(a0, b0), pt(a1, b0), pt(a1, b1), pt(a0, b1)});
}

}  // namespace

TEST(FlowNetwork, CrossingSquaresGiveOneTraceOfKnownLength) {
  // x = 5 square over y,z in [2,8]; y = 5 square over z,x in [3,6] x [4,9]: trace x = 5, y = 5, z in [3,6].
  const Network n = build({square(0, 5, 2, 8, 2, 8), square(1, 5, 3, 6, 4, 9)});
  ASSERT_EQ(n.intersections(), 1);
  const Trace& t = *std::find_if(n.traces.begin(), n.traces.end(), [](const Trace& t) { return t.b >= 0; });
  EXPECT_NEAR(t.length(), 3.0, 1e-12);
  EXPECT_NEAR(t.midpoint().z(), 4.5, 1e-12);
  EXPECT_NEAR(t.midpoint().x(), 5.0, 1e-12);
  EXPECT_EQ(n.clusters.size(), 1u);
}

TEST(FlowNetwork, BoundaryTracesOfAPersistentPlane) {
  const Network n = build({test::plane({0, 0, 4}, Vec3::UnitZ())});
  ASSERT_EQ(n.fractures.size(), 1u);
  EXPECT_NEAR(n.fractures[0].area, 100.0, 1e-9);
  EXPECT_EQ(n.traces.size(), 4u);  // on x-, x+, y-, y+
  EXPECT_EQ(n.fractures[0].faces, 0b1111);
  for (const Trace& t : n.traces) EXPECT_NEAR(t.length(), 10.0, 1e-9);
}

// Rule: discs that only touch (overlap of the chords <= tolerance) are not connected; the contact is
// counted in short_traces.
TEST(FlowNetworkRules, TouchingFracturesAreNotConnected) {
  // y = 5 square ending exactly at x = 5 where the x = 5 square is: its rim edge lies on the other.
  // A disc that touches another in a point: square y=5 over z in [3,6], x in [5.0, 9]... point contact:
  const Network touch = build({square(0, 5, 2, 8, 2, 8), polygon_fracture({{5, 5, 8}, {6, 5, 9}, {5, 6, 9.5}})});
  EXPECT_EQ(touch.intersections(), 0);
  EXPECT_EQ(touch.stats.short_traces, 1);
  EXPECT_EQ(touch.clusters.size(), 2u);
}

// Rule: an intersection on a fracture's rim (a T: one fracture ends on the other) is a trace on the rim
// of the one and inside the other.
TEST(FlowNetworkRules, RimOnFractureIsATrace) {
  const Network n = build({square(0, 5, 2, 8, 2, 8), square(1, 5, 3, 6, 5, 9)});  // x from 5 to 9
  ASSERT_EQ(n.intersections(), 1);
  for (const Trace& t : n.traces)
    if (t.b >= 0) {
      EXPECT_NEAR(t.length(), 3.0, 1e-12);
    }
  // Meshes conformingly: one cluster, the trace shared.
  const Discretisation d = build_mesh(n, 0.5);
  EXPECT_EQ(d.steiner_nodes, 0);
  EXPECT_GT(d.min_angle_deg, 10.0);
}

// Rule: a trace shorter than the tolerance is dropped. Tolerance 1e-9 x diagonal = 1.7e-8 m.
TEST(FlowNetworkRules, TraceShorterThanToleranceIsDropped) {
  const double overlap = 1e-9;  // the y = 5 square reaches 1e-9 m past the x = 5 square's edge z = 8
  const Network n = build({square(0, 5, 2, 8, 2, 8), square(1, 5, 8 - overlap, 9, 4, 6)});
  EXPECT_EQ(n.intersections(), 0);
  EXPECT_EQ(n.stats.short_traces, 1);
  const Network m = build({square(0, 5, 2, 8, 2, 8), square(1, 5, 8 - 1e-6, 9, 4, 6)});
  EXPECT_EQ(m.intersections(), 1);
}

// Rule: of two coplanar overlapping fractures the one of higher index is removed and reported.
TEST(FlowNetworkRules, CoplanarOverlapRemovesTheLater) {
  const Network n = build({square(2, 5, 1, 6, 1, 6), square(2, 5 + 1e-10, 4, 9, 4, 9), square(2, 5, 7.5, 9, 1, 2)});
  EXPECT_EQ(n.stats.coplanar_removed, 1);
  ASSERT_EQ(n.stats.coplanar_ids.size(), 1u);
  EXPECT_EQ(n.stats.coplanar_ids[0], 1);
  EXPECT_EQ(n.fractures.size(), 2u);  // the coplanar one that does not overlap stays
}

// Rule: a fracture lying in a face of the domain is not part of the rock mass: dropped and counted.
TEST(FlowNetworkRules, FractureInADomainFaceIsDropped) {
  const Network n = build({square(2, 10, 1, 6, 1, 6), square(2, 10 + 1e-9, 1, 6, 1, 6), square(2, 3, 1, 6, 1, 6)});
  EXPECT_EQ(n.stats.on_boundary, 2);
  EXPECT_EQ(n.fractures.size(), 1u);
  const Network out = build({square(2, 12, 1, 6, 1, 6)});
  EXPECT_EQ(out.stats.outside, 1);
  EXPECT_TRUE(out.fractures.empty());
}

TEST(FlowNetwork, DiscIsAnNGonOfTheSameArea) {
  const Network n = build({test::disc({5, 5, 5}, 2.0, {0.3, 0.2, 1.0})});
  ASSERT_EQ(n.fractures.size(), 1u);
  EXPECT_NEAR(n.fractures[0].area, kPi * 4.0, 1e-9);
  EXPECT_EQ(n.fractures[0].polygon.size(), 16u);
}

TEST(FlowNetwork, PatchesOfANonPersistentSetArePieces) {
  blocks::Fracture f = test::plane({0, 0, 5}, Vec3::UnitZ());
  f.shape = blocks::FractureShape::Patches;
  f.persistence = 0.25;
  f.patch_size = 2.0;
  f.patch_seed = 7;
  const Network n = build({f});
  double area = 0;
  for (const NetworkFracture& p : n.fractures) {
    EXPECT_EQ(p.source, 0);
    area += p.area;
  }
  EXPECT_GT(n.fractures.size(), 20u);
  EXPECT_NEAR(area, 0.25 * 100.0, 2.0);  // the patches of the cells cut by the box edges are clipped
}

// Isolated clusters (no boundary-condition face) are removed; dead ends only on request.
TEST(FlowNetwork, IsolatedAndDeadEndRemoval) {
  const std::vector<blocks::Fracture> fr = {
      square(0, 5, -1, 11, 2, 8),  // x = 5, spans y: touches y- and y+
      square(1, 5, 1, 4, 3, 7),    // y = 5, x in [3, 7] crosses it: a dead end
      square(2, 9, 1, 2, 1, 2),    // isolated
  };
  NetworkSettings s;
  const std::uint8_t bc = 0b1100;  // y- and y+
  const Network keep = build_network(with_ids(fr), kLo, kHi, s, bc);
  EXPECT_EQ(keep.fractures.size(), 2u);
  EXPECT_EQ(keep.stats.isolated_removed, 1);
  s.remove_dead_ends = true;
  const Network pruned = build_network(with_ids(fr), kLo, kHi, s, bc);
  EXPECT_EQ(pruned.fractures.size(), 1u);
  EXPECT_EQ(pruned.stats.dead_ends_removed, 1);
}

// Cluster counts of a random network against an independent brute-force check: every pair tested by
// clipping each edge of one polygon against the other polygon's plane and testing the crossing point
// for inclusion, then connected components by depth-first search.
TEST(FlowNetwork, ClustersMatchBruteForce) {
  Rng rng(42);
  std::vector<blocks::Fracture> fr;
  for (int i = 0; i < 150; ++i)
    fr.push_back(test::disc({rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10)}, rng.uniform(0.5, 1.8),
                            rng.unit_vector()));
  const Network net = build(fr);
  const int n = int(net.fractures.size());
  auto inside = [](const NetworkFracture& f, const Vec3& x) {
    for (std::size_t k = 0; k < f.polygon.size(); ++k) {
      const Vec3& a = f.polygon[k];
      const Vec3& b = f.polygon[(k + 1) % f.polygon.size()];
      if ((b - a).cross(x - a).dot(f.normal) < 0) return false;
    }
    return true;
  };
  auto edge_hits = [&](const NetworkFracture& a, const NetworkFracture& b) {
    for (std::size_t k = 0; k < a.polygon.size(); ++k) {
      const Vec3& p = a.polygon[k];
      const Vec3& q = a.polygon[(k + 1) % a.polygon.size()];
      const double sp = b.normal.dot(p - b.origin), sq = b.normal.dot(q - b.origin);
      if (sp * sq >= 0) continue;
      if (inside(b, p + sp / (sp - sq) * (q - p))) return true;
    }
    return false;
  };
  std::vector<std::vector<int>> adj(n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (edge_hits(net.fractures[i], net.fractures[j]) || edge_hits(net.fractures[j], net.fractures[i]))
        adj[i].push_back(j), adj[j].push_back(i);
  std::vector<int> comp(n, -1);
  int count = 0;
  std::function<void(int)> dfs = [&](int i) {
    for (int j : adj[i])
      if (comp[j] < 0) comp[j] = comp[i], dfs(j);
  };
  for (int i = 0; i < n; ++i)
    if (comp[i] < 0) comp[i] = count++, dfs(i);
  EXPECT_EQ(int(net.clusters.size()), count);
  EXPECT_GT(net.intersections(), 50);
  EXPECT_LT(count, n);  // the check is not vacuous: some fractures are connected
  for (const Cluster& c : net.clusters)
    for (int f : c.fractures) EXPECT_EQ(comp[f], comp[c.fractures[0]]);
}
