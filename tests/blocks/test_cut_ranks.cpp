// The cut on ranks without MPI: every rank's share computed in turn (cut_share needs no communication),
// sent through its byte encoding and assembled; the model must be bitwise the serial cut() at 1 to 5
// ranks (tests/mpi runs the same through MPI on 1, 2 and 3 ranks).
#include <gtest/gtest.h>

#include "blocks/cut_ranks.hpp"
#include "blocks/cutter.hpp"
#include "cut_scenes.hpp"

namespace talus::blocks {
namespace {

/// What the ranks would make, each share through its encoding (as rank 0 receives it).
Model cut_in_turn(const ModelSettings& s, std::uint64_t seed, int ranks, std::vector<long>* per_rank = nullptr) {
  std::vector<CutShare> shares;
  for (int r = 0; r < ranks; ++r) {
    CutShare c = cut_share(s, seed, r, ranks);
    if (per_rank) per_rank->push_back(long(c.blocks.size()));
    shares.push_back(r == 0 ? std::move(c) : decode_cut_share(encode(c)));
  }
  return assemble_cut(s, std::move(shares));
}

TEST(CutRanks, SameModelAsSerialAtOneToFiveRanks) {
  for (const test::CutScene& scene : test::cut_scenes()) {
    const Model serial = cut(scene.settings, scene.seed);
    for (int ranks = 1; ranks <= 5; ++ranks) {
      const Model m = cut_in_turn(scene.settings, scene.seed, ranks);
      const std::string d = test::first_difference(serial, m);
      EXPECT_EQ(d, "") << scene.name << " on " << ranks << " ranks";
    }
  }
}

TEST(CutRanks, EveryRankCutsAShare) {
  // 3 persistent sets (11 x 11 x 6 blocks): shared out after the second set (121 columns); no rank idle,
  // none with more than twice its fair share.
  for (int ranks = 2; ranks <= 4; ++ranks) {
    const test::CutScene scene = test::cut_scenes()[0];
    std::vector<long> per_rank;
    const Model m = cut_in_turn(scene.settings, scene.seed, ranks, &per_rank);
    long total = 0;
    for (long n : per_rank) {
      EXPECT_GT(n, 0) << ranks;
      EXPECT_LT(double(n), 2.0 * double(m.blocks.size()) / ranks) << ranks;
      total += n;
    }
    EXPECT_EQ(total, long(m.blocks.size()));
  }
  // A DFN in a box with no joint set: shared out during the fracture rounds of the one intact block.
  const test::CutScene dfn = test::cut_scenes()[1];
  const CutShare c = cut_share(dfn.settings, dfn.seed, 0, 3);
  EXPECT_EQ(c.split.rfind("fracture rounds", 0), 0u) << c.split;
  EXPECT_GE(c.shared_pieces, 24);
}

}  // namespace
}  // namespace talus::blocks
