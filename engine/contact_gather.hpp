#pragma once
/// The per-body sums of a ContactModel: each block's contact force, torque about its centroid and sum of force
/// magnitudes, gathered per block over a list of its pairs in pair order (so in sub-contact order, independent
/// of the thread count). The lists hold only the pairs that carry force (not the approach rule's, not empty,
/// not all inert): without the pairs it skips, the gather has no unpredictable branch.
#include <cstdint>
#include <vector>

#include "contact/broad_phase.hpp"
#include "engine/contact_laws.hpp"
#include "engine/sub_contact_store.hpp"
#include "engine/world.hpp"

namespace talus::engine {

class ContactGather {
 public:
  /// Per-body lists (CSR) of the indices of the pairs of `pairs` that name the block, in pair order.
  void index(const World& world, const std::vector<contact::BodyPair>& pairs);
  /// Whether each pair carries force, from the store's rules and slots, and every block's list.
  void classify(const World& world, const SubContactStore& store, const ContactLaws& laws,
                const std::vector<contact::BodyPair>& pairs);
  /// Pair k again, and the lists of its two blocks if that changes whether it carries force.
  void classify(const SubContactStore& store, const ContactLaws& laws, const std::vector<contact::BodyPair>& pairs,
                std::size_t k);
  /// Adds each block's resultant to `world`: the pair resultants of `resultant` stamped `stamp` (a pair of four
  /// slots that the law kernel summed in this pass), else the sum over the pair's slots in the same order.
  void gather(World& world, const SubContactStore& store, const double* resultant, double stamp) const;

 private:
  /// True if the gather adds pair k's forces (the store's rule valid for k).
  bool carries_force(const SubContactStore& store, const ContactLaws& laws, std::size_t k) const;
  /// The list of block i (active_pairs_, body_active_) from pair_active_.
  void list(BodyId i, const std::vector<contact::BodyPair>& pairs);
  std::vector<int> body_begin_, body_pairs_;
  // Per block i, at body_begin_[i], the body_active_[i] pairs of body_pairs_ that carry force, each as 2 k + 1 if
  // i is the pair's b, else 2 k.
  std::vector<int> active_pairs_, body_active_;
  std::vector<std::uint8_t> pair_active_;  // per pair: carries_force() when it was last classified
};

}  // namespace talus::engine
