#pragma once
/// When a ContactModel re-detects which pairs (docs/engine.md, "Geometry update distance"). By default the
/// narrow phase runs every step. With geometry_update_distance d > 0 it runs only for the pairs of blocks that
/// have moved (translation + rotation x bounding radius) by more than d since their last detection (the moved
/// rule); the other sub-contacts are advanced kinematically from the rigid motion of their two blocks. Pairs
/// within 2 d are kept, so no new contact can be missed in between. A kept sub-contact keeps its type, normal
/// and area weight, so a pair is also re-detected as soon as the relative motion of its blocks since its
/// detection could exceed half its normal margin (contact::Manifold::normal_margin; the margin rule). A pair
/// whose sub-contacts all have area 0 under a law without tension carries nothing until it could penetrate: it
/// is re-detected only once it could have got deeper along its normal than that allowance (the approach rule,
/// docs/engine.md, "Inert pairs").
#include <cstdint>
#include <tuple>
#include <vector>

#include "contact/broad_phase.hpp"
#include "core/fields.hpp"
#include "engine/contact_laws.hpp"
#include "engine/sub_contact_store.hpp"
#include "engine/world.hpp"

namespace talus::engine {

// The re-detection tests of a kept sub-contact, `tolerance` = normal_margin_tolerance (r_a + r_b): the margin
// rule (its drift bounds any relative displacement of the blocks) and the approach rule (its drift bounds how
// much deeper the pair got along its normal: re-detected once it could be tolerance / 2 deep).
inline bool margin_exceeded(double drift, double margin, double tolerance) { return 2.0 * drift > margin + tolerance; }
inline bool approach_exceeded(double overlap, double drift, double tolerance) {
  return overlap + drift > 0.5 * tolerance;
}

/// The pose of each block at its last detection: what the moved rule measures against, restored by a checkpoint.
struct DetectedPoses {
  std::vector<Vec3> position;     ///< [m]
  std::vector<Quat> orientation;  ///< principal frame -> world
  static constexpr auto fields() {
    return std::tuple{field("detected_position", &DetectedPoses::position),
                      field("detected_orientation", &DetectedPoses::orientation)};
  }
};
static_assert(covers_struct<DetectedPoses>(), "a member of DetectedPoses is not in DetectedPoses::fields()");

class DetectionSchedule {
 public:
  /// `update_distance` d [m] (0: detect every step), `tolerance` normal_margin_tolerance [-].
  DetectionSchedule(int bodies, double update_distance, double tolerance);

  /// The moved rule: flags the blocks that moved or turned by more than d since their last detection (all of them
  /// when a detection is due or d = 0); true if any.
  bool flag_moved(const World& world);
  /// The margin and approach rules: the kept pairs of `pairs` (the store's) to re-detect, from the tests of the
  /// last law pass, or after a restart from the restored list.
  void flag_pairs(const World& world, const SubContactStore& store, const ContactLaws& laws,
                  const std::vector<contact::BodyPair>& pairs);
  /// The pairs flag_pairs() flagged, sorted, and as indices into its pairs.
  const std::vector<contact::BodyPair>& flagged() const { return redetect_; }
  const std::vector<std::size_t>& flagged_indices() const { return redetect_pairs_; }
  /// Per pair of `pairs` (the broad phase's after its update): 1 if it keeps its sub-contacts (neither block
  /// moved, not flagged).
  const std::vector<std::uint8_t>& kept_pairs(const std::vector<contact::BodyPair>& pairs);
  /// Records the poses of the moved blocks as their poses at detection.
  void record_poses(const World& world);
  /// A detection is due at the next step (at the start, and after a restart that says so).
  bool detection_due() const { return need_detection_; }
  void detected() { need_detection_ = false; }

  /// True if pair k of the store follows the approach rule: all its sub-contacts inert under a law that carries no
  /// tension, none deeper than tolerance (r_a + r_b) / 4 at detection. Law indices from the store, or
  /// (law_indexed false: a list restored from a checkpoint) from the features.
  bool kept_by_approach(const World& world, const SubContactStore& store, const ContactLaws& laws,
                        const std::vector<contact::BodyPair>& pairs, std::size_t k, bool law_indexed) const;
  /// The law pass's rule of pair k (PairRule) from the current list (the store's law indices valid).
  std::uint8_t pair_rule(const World& world, const SubContactStore& store, const ContactLaws& laws,
                         const std::vector<contact::BodyPair>& pairs, std::size_t k) const;

  // ---- checkpoint / restart ----
  const DetectedPoses& detected_poses() const { return detected_; }
  void restore(const DetectedPoses& poses, bool need_detection);

 private:
  double update_distance_, tolerance_;
  std::vector<std::uint8_t> moved_;          // per block: moved beyond the update distance
  std::vector<contact::BodyPair> redetect_;  // pairs whose drift reached half their normal margin, sorted
  std::vector<std::size_t> redetect_pairs_;  // the same pairs as indices into the store's pairs
  std::vector<std::uint8_t> kept_;           // kept_pairs()
  DetectedPoses detected_;                   // per block, at its last detection
  bool need_detection_ = true;
};

}  // namespace talus::engine
