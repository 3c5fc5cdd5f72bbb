// The three broad phases against each other and against the definition (pairs whose bounds, inflated by
// half the interaction range, overlap), and the Verlet-skin rebuild rule.
#include <gtest/gtest.h>

#include "contact/broad_phase.hpp"
#include "core/rng.hpp"

namespace talus::contact {
namespace {

using blocks::Aabb;

std::vector<Aabb> random_scene(Rng& rng, int n, double extent) {
  std::vector<Aabb> boxes(n);
  for (int i = 0; i < n; ++i) {
    const Vec3 c(rng.uniform(0, extent), rng.uniform(0, extent), rng.uniform(0, extent));
    // Mostly unit-sized bodies, a few large ones (a boundary block spans many cells).
    const double s = rng.uniform() < 0.02 ? rng.uniform(3, 8) : rng.uniform(0.2, 1.2);
    const Vec3 h(s * rng.uniform(0.3, 1.0), s * rng.uniform(0.3, 1.0), s * rng.uniform(0.3, 1.0));
    boxes[i].min = c - h;
    boxes[i].max = c + h;
  }
  // A floor wall z <= 0.5 (unbounded in x and y).
  boxes[n / 2].min = Vec3::Constant(-std::numeric_limits<double>::infinity());
  boxes[n / 2].max = Vec3(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0.5);
  return boxes;
}

std::vector<BodyPair> definition(const std::vector<Aabb>& b, double range) {
  std::vector<BodyPair> out;
  for (int i = 0; i < int(b.size()); ++i)
    for (int j = i + 1; j < int(b.size()); ++j) {
      Aabb x = b[i], y = b[j];
      x.min.array() -= range / 2;
      x.max.array() += range / 2;
      y.min.array() -= range / 2;
      y.max.array() += range / 2;
      if (x.overlaps(y)) out.push_back({i, j});
    }
  return out;
}

TEST(BroadPhase, ThreeImplementationsGiveTheSamePairs) {
  Rng rng(5);
  for (int scene = 0; scene < 6; ++scene) {
    const int n = 300 + 200 * scene;
    const std::vector<Aabb> boxes = random_scene(rng, n, 6.0 + scene * 2.0);
    BroadPhaseSettings s;
    s.interaction_range = 0.05;
    auto grid = make_cell_grid(s), tree = make_aabb_tree(s), brute = make_brute_force(s);
    ASSERT_TRUE(grid->update(boxes));
    ASSERT_TRUE(tree->update(boxes));
    ASSERT_TRUE(brute->update(boxes));
    const auto expected = definition(boxes, s.interaction_range);
    EXPECT_GT(expected.size(), std::size_t(n));
    EXPECT_EQ(brute->pairs(), expected) << "scene " << scene;
    EXPECT_EQ(grid->pairs(), expected) << "scene " << scene;
    EXPECT_EQ(tree->pairs(), expected) << "scene " << scene;
  }
}

TEST(BroadPhase, VerletSkinRebuildsOnlyWhenNeeded) {
  Rng rng(9);
  std::vector<Aabb> boxes = random_scene(rng, 400, 8.0);
  BroadPhaseSettings s;
  s.skin = 0.1;
  s.interaction_range = 0.02;
  auto grid = make_cell_grid(s);
  EXPECT_TRUE(grid->update(boxes));
  // Moves smaller than the skin: no rebuild, and the kept list still holds every pair now in range.
  for (int step = 0; step < 5; ++step) {
    for (Aabb& b : boxes) {
      if (!b.min.allFinite()) continue;
      const Vec3 d = rng.unit_vector() * 0.019;  // 5 steps x 0.019 = 0.095 < skin
      b.min += d;
      b.max += d;
    }
    EXPECT_FALSE(grid->update(boxes));
    const auto now = definition(boxes, s.interaction_range);
    for (const BodyPair& p : now) EXPECT_TRUE(std::binary_search(grid->pairs().begin(), grid->pairs().end(), p));
  }
  EXPECT_EQ(grid->rebuilds(), 1u);
  // One body moving further than the skin forces a rebuild.
  boxes[3].min.x() += 0.2;
  boxes[3].max.x() += 0.2;
  EXPECT_TRUE(grid->update(boxes));
  EXPECT_EQ(grid->rebuilds(), 2u);
  // Adding a body forces one too.
  boxes.push_back(boxes[0]);
  EXPECT_TRUE(grid->update(boxes));
}

TEST(BroadPhase, NanBoxesOverlapNothing) {
  std::vector<Aabb> boxes(3);
  boxes[0].min = Vec3::Zero();
  boxes[0].max = Vec3::Ones();
  boxes[1] = boxes[0];
  boxes[2].min = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  boxes[2].max = boxes[2].min;
  for (auto make : {make_cell_grid, make_aabb_tree, make_brute_force}) {
    auto bp = make(BroadPhaseSettings{});
    bp->update(boxes);
    ASSERT_EQ(bp->pairs().size(), 1u);
    EXPECT_EQ(bp->pairs()[0], (BodyPair{0, 1}));
  }
}

}  // namespace
}  // namespace talus::contact
