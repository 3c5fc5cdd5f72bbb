#pragma once
/// Broad phase: candidate pairs from axis-aligned boxes with a Verlet skin.
///
/// update() takes the tight world bounds of every body. Each body's box is stored inflated by
/// interaction_range/2 + skin; the pair list (pairs whose stored boxes overlap) is rebuilt only when some
/// body's bounds, inflated by interaction_range/2, have left its stored box. Between rebuilds the list
/// therefore still contains every pair whose bounds are within interaction_range of each other.
#include <memory>
#include <utility>
#include <vector>

#include "blocks/polyhedron.hpp"
#include "contact/settings.hpp"
#include "core/types.hpp"

namespace talus::contact {

/// Candidate pair, always a < b; lists are sorted by (a, b).
struct BodyPair {
  BodyId a = -1, b = -1;
  friend bool operator==(const BodyPair&, const BodyPair&) = default;
  friend bool operator<(const BodyPair& x, const BodyPair& y) { return x.a < y.a || (x.a == y.a && x.b < y.b); }
};

class BroadPhase {
 public:
  explicit BroadPhase(BroadPhaseSettings s) : settings_(s) {}
  virtual ~BroadPhase() = default;

  /// Bodies are 0..bounds.size()-1. Returns true when the pair list was rebuilt. A change in the
  /// number of bodies forces a rebuild. Unbounded (infinite) boxes are allowed (half-space walls).
  bool update(const std::vector<blocks::Aabb>& bounds);
  /// Candidate pairs (sorted, a < b) of the last rebuild.
  const std::vector<BodyPair>& pairs() const { return pairs_; }
  std::uint64_t rebuilds() const { return rebuilds_; }
  const BroadPhaseSettings& settings() const { return settings_; }
  /// Forces a rebuild at the next update().
  void invalidate() { stored_.clear(); }

 protected:
  /// All pairs (a < b, sorted) whose boxes overlap (closed intervals).
  virtual void find_pairs(const std::vector<blocks::Aabb>& boxes, std::vector<BodyPair>& out) = 0;

 private:
  void sort_pairs();
  BroadPhaseSettings settings_;
  std::vector<blocks::Aabb> stored_;
  std::vector<BodyPair> pairs_;
  std::uint64_t rebuilds_ = 0;
  std::vector<BodyPair> sort_buffer_;  // scratch of sort_pairs()
  std::vector<std::size_t> sort_start_, sort_fill_;
};

/// Uniform cell grid (default): cell size from the median box size; boxes spanning too many cells are
/// tested against all others.
std::unique_ptr<BroadPhase> make_cell_grid(BroadPhaseSettings s);
/// FCL dynamic AABB tree.
std::unique_ptr<BroadPhase> make_aabb_tree(BroadPhaseSettings s);
/// O(N^2) reference.
std::unique_ptr<BroadPhase> make_brute_force(BroadPhaseSettings s);
/// By settings.kind.
std::unique_ptr<BroadPhase> make_broad_phase(BroadPhaseSettings s);

}  // namespace talus::contact
