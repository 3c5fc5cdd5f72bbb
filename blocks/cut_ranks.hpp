#pragma once
/// The cut on ranks (docs/blocks.md, "Cutting on ranks"; docs/performance/distributed.md): each rank cuts its own part of the domain and
/// the gathered model is exactly the serial one of blocks::cut() (same blocks, same order, same
/// statistics), at any number of ranks.
///
/// Rule: every rank cuts the first levels (intact domain, then joint set by joint set, then fracture
/// rounds of a block) until there are at least 8 pieces per rank; those pieces are then shared out by
/// recursive coordinate bisection of their centroids weighted by volume, and each piece belongs, with
/// every block later cut from it, to the one rank whose bisection cell holds its centroid. A piece is
/// never cut by a subdomain wall, so nothing has to be rejoined: its blocks are those of the serial cut.
/// Each piece carries its position in the serial order (a key), and rank 0 sorts the gathered blocks by
/// it. Sliver merging after an excavation looks at neighbours across the whole model: the kept pieces of
/// blocks the excavation crossed go to rank 0, which merges them as the serial cut does.
///
///   blocks::Model m = blocks::cut_on_ranks(settings, seed, comm);  // rank 0: the model; others: no blocks
#include <cstdint>
#include <string>
#include <vector>

#include "blocks/model.hpp"
#include "blocks/settings.hpp"
#include "core/comm.hpp"

namespace talus::blocks {

/// One rank's part of the cut, before the gather.
struct CutShare {
  int rank = 0, ranks = 1;
  Model model;                                  ///< fractures, tolerance, intact volume; this rank's counts
  std::vector<Polyhedron> blocks;               ///< the blocks of this rank's pieces
  std::vector<std::vector<std::int32_t>> keys;  ///< serial-order key of each block
  /// Pieces this rank's excavation rounds removed: key and volume [m^3] (summed in key order).
  std::vector<std::pair<std::vector<std::int32_t>, double>> removed;
  long cuts_before_split = 0;    ///< cuts every rank made before the pieces were shared out
  long merged_before_split = 0;  ///< sliver merges (uncut) before the split
  std::string split = "none";    ///< where the pieces were shared out ("joint set 2", "fracture round 40")
  long shared_pieces = 0;        ///< pieces shared out at the split
  double seconds = 0.0;          ///< wall time of this rank's cut [s]
};

/// Rank `rank` of `ranks` cuts its part (no communication: the split is decided alike on every rank).
CutShare cut_share(const ModelSettings& s, std::uint64_t seed, int rank, int ranks);
/// The serial model from every rank's share (in rank order): blocks sorted by key, sliver merging after
/// an excavation, statistics as cut() computes them.
Model assemble_cut(const ModelSettings& s, std::vector<CutShare> shares);

/// Share as bytes, and back (what a rank sends rank 0).
Bytes encode(const CutShare& c);
CutShare decode_cut_share(std::span<const std::byte> b);

/// How the cut was shared (summary `parallel.cut`).
struct RankCutReport {
  std::string split;                     ///< as CutShare::split
  long shared_pieces = 0;                ///< pieces shared out at the split
  long cuts_before_split = 0;            ///< cuts made on every rank before it
  std::vector<long> blocks_per_rank;     ///< final blocks each rank cut (rank 0 only)
  std::vector<double> seconds_per_rank;  ///< wall time of each rank's part [s] (rank 0 only)
};

/// cut_share() on every rank of `comm`, gathered at rank 0 and assembled there: rank 0 gets the model
/// cut() makes; the other ranks get the fractures and tolerance with no blocks. A failure on any rank is
/// a failure on every rank (Comm::agree).
Model cut_on_ranks(const ModelSettings& s, std::uint64_t seed, const Comm& comm, RankCutReport* report = nullptr);

}  // namespace talus::blocks
