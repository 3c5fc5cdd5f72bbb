// Run under mpiexec on 1, 2 and 3 ranks (tests/mpi/CMakeLists.txt): the collectives of mpi::MpiComm, a
// failure on one rank reaching every rank, and the cut on ranks giving bitwise the serial model.
#include <gtest/gtest.h>

#include "blocks/cut_ranks.hpp"
#include "blocks/cutter.hpp"
#include "cut_scenes.hpp"
#include "mpi/comm.hpp"

namespace talus {
namespace {

const Comm* g_world = nullptr;

TEST(MpiComm, SumIsBitwiseTheSameOnEveryRankAndInRankOrder) {
  const Comm& c = *g_world;
  std::vector<double> v = {0.1 * (c.rank() + 1), 1e16 * (c.rank() % 2 ? -1 : 1), 1.0};
  c.sum(v);
  double expect0 = 0, expect1 = 0;
  for (int r = 0; r < c.size(); ++r) expect0 += 0.1 * (r + 1), expect1 += 1e16 * (r % 2 ? -1 : 1);
  EXPECT_EQ(v[0], expect0);  // bitwise: the same additions in the same order
  EXPECT_EQ(v[1], expect1);
  EXPECT_EQ(v[2], double(c.size()));
  Bytes mine(reinterpret_cast<const std::byte*>(v.data()), reinterpret_cast<const std::byte*>(v.data() + 3));
  for (const Bytes& b : c.all_gather(mine)) EXPECT_EQ(b, mine);  // every rank holds the same bits
}

TEST(MpiComm, GatherAndBroadcastInRankOrder) {
  const Comm& c = *g_world;
  ByteWriter w;
  w.put(std::string(std::size_t(c.rank() + 1), char('a' + c.rank())));
  const std::vector<Bytes> parts = c.gather(w.bytes(), 0);
  if (c.root()) {
    ASSERT_EQ(int(parts.size()), c.size());
    for (int r = 0; r < c.size(); ++r)
      EXPECT_EQ(ByteReader(parts[std::size_t(r)]).get<std::string>(), std::string(std::size_t(r + 1), char('a' + r)));
  } else {
    EXPECT_TRUE(parts.empty());
  }
  Bytes b = c.root() ? Bytes{std::byte{7}, std::byte{9}} : Bytes{};
  c.broadcast(b, 0);
  EXPECT_EQ(b, (Bytes{std::byte{7}, std::byte{9}}));
}

TEST(MpiComm, FailureOnTheLastRankReachesEveryRank) {
  const Comm& c = *g_world;
  mpi::MpiComm fresh(mpi::native(c));  // its own failure state: the agreed failure ends only this Comm's run
  const int bad = c.size() - 1;
  try {
    fresh.collectively([&] {
      if (fresh.rank() == bad) throw InputError("case.toml", 4, "joint_set[0].spacing", "must be positive");
    });
    FAIL() << "every rank must throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "case.toml");
    EXPECT_EQ(e.key(), "joint_set[0].spacing");
    const std::string where =
        c.size() > 1 ? "rank " + std::to_string(bad) + " of " + std::to_string(c.size()) + ": " : "";
    EXPECT_EQ(e.message(), where + "must be positive");
  }
  EXPECT_TRUE(c.size() == 1 || fresh.failure_agreed());
}

TEST(MpiCut, SameModelAsSerialOnTheseRanks) {
  const Comm& c = *g_world;
  for (const blocks::test::CutScene& scene : blocks::test::cut_scenes()) {
    blocks::RankCutReport report;
    const blocks::Model m = blocks::cut_on_ranks(scene.settings, scene.seed, c, &report);
    if (!c.root()) {
      EXPECT_TRUE(m.blocks.empty());
      EXPECT_FALSE(m.fractures.empty() && !scene.settings.dfn.empty());
      continue;
    }
    const blocks::Model serial = blocks::cut(scene.settings, scene.seed);
    EXPECT_EQ(blocks::test::first_difference(serial, m), "") << scene.name << " on " << c.size() << " ranks";
    EXPECT_EQ(int(report.blocks_per_rank.size()), c.size());
    EXPECT_EQ(int(report.seconds_per_rank.size()), c.size());
  }
}

TEST(MpiCut, MoreRanksThanPiecesIsBadInputOnEveryRank) {
  const Comm& c = *g_world;
  if (c.size() < 2) GTEST_SKIP() << "needs 2 ranks or more";
  mpi::MpiComm fresh(mpi::native(c));
  blocks::ModelSettings s;  // one intact block, nothing cuts it
  s.domain.max = Vec3(1, 1, 1);
  try {
    (void)blocks::cut_on_ranks(s, 1, fresh);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("1 pieces to share among " + std::to_string(c.size()) + " ranks"), std::string::npos)
        << e.message();
  }
}

}  // namespace
}  // namespace talus

int main(int argc, char** argv) {
  talus::mpi::Environment mpi_env(argc, argv, /*force=*/true);
  talus::g_world = &mpi_env.comm();
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  // Every rank's verdict: a failure on any rank fails the test on rank 0 too.
  std::vector<double> failed = {double(rc != 0)};
  mpi_env.comm().sum(failed);
  return failed[0] > 0 ? 1 : 0;
}
