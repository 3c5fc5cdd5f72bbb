#pragma once
/// The sub-contact storage of a ContactModel: every per-sub-contact array, the pair ranges that index them, and
/// the writing of detected manifolds into them.
///
/// Every sub-contact of every manifold carries one joints::ContactHistory. Histories are kept in contiguous
/// arrays, one range of slots per broad-phase pair in feature order (so the list in key order (body a, body b,
/// feature id) is the pairs' ranges in pair order), and matched by feature to the new manifold of each detected
/// pair, so the shear history of a sub-contact persists across steps and pair-list rebuilds as long as the same
/// two features touch (contact/manifold.hpp, feature_id).
///
/// Storage: the sub-contacts of pair k of the broad phase's pairs are the slots [pair_begin(k), pair_begin(k) +
/// pair_count(k)) of every per-slot array, in feature order. After a rebuild the ranges are consecutive (compact);
/// a re-detection that changes a pair's count leaves holes (slots of no pair), removed by compact(), which with
/// the split layout also stores the approach rule's pairs after all others (docs/engine.md, "Split layout").
#include <array>
#include <cstdint>
#include <tuple>
#include <vector>

#include "contact/manifold.hpp"
#include "core/fields.hpp"
#include "core/huge_pages.hpp"
#include "engine/contact_detection.hpp"
#include "engine/contact_laws.hpp"
#include "engine/world.hpp"
#include "joints/contact_state.hpp"

namespace talus::engine {

/// Sub-contacts per fixed chunk of the deterministic energy sums (the law pass sums each chunk in sub-contact
/// order, then the chunks in order, so that no sum depends on the thread count).
inline constexpr std::size_t kEnergyChunk = 1024;

/// How the law pass steps a pair (SubContactStore::pair_rule). Depends only on the pair's sub-contacts as
/// detected (the geometry of inert ones is not advanced), so it is set when they are written.
enum PairRule : std::uint8_t {
  kPairGeneral = 0,   ///< each sub-contact by its law's path
  kPairApproach = 1,  ///< all inert under a law without tension: the approach rule (DetectionSchedule)
  kPairVector = 2,    ///< every sub-contact with an area and a law with a vector kernel: the kernel's while kept
};

/// The sub-contacts, one entry per sub-contact in every array: the list a checkpoint restores. One declaration:
/// the store resizes, copies and compacts every member of fields(), the checkpoint writes and reads them. Adding a
/// per-sub-contact field: declare it here and list it in fields() (the assertion below fails until it is listed).
struct SubContactArrays {
  HugePageVector<BodyId> a, b;
  HugePageVector<std::uint64_t> feature;
  HugePageVector<contact::ContactType> type;
  HugePageVector<Vec3> point;      ///< world point [m]
  HugePageVector<Vec3> normal;     ///< from a to b [-]
  HugePageVector<double> area;     ///< area used by the law [m^2]
  HugePageVector<double> overlap;  ///< closing positive [m]
  HugePageVector<joints::ContactHistory> history;
  HugePageVector<Vec3> force;            ///< total force on b (law + dashpot) [N]
  HugePageVector<double> normal_force;   ///< law normal force on b, compressive positive [N]
  HugePageVector<double> elastic;        ///< elastic energy [J]
  HugePageVector<std::uint8_t> events;   ///< joints::ContactEvent bits of the last step
  HugePageVector<double> normal_margin;  ///< contact::Manifold::normal_margin of the pair at detection [m]
  /// Upper bound of the relative displacement of any two points of the pair's blocks since the pair's
  /// detection [m] (sum over the steps without re-detection); the pair is re-detected when 2 drift > margin.
  /// For a pair under the approach rule (DetectionSchedule::kept_by_approach): an upper bound of how much deeper
  /// it got along its normal since its detection [m] (signed); re-detected when overlap + drift exceeds
  /// normal_margin_tolerance (r_a + r_b) / 2.
  HugePageVector<double> drift;
  std::size_t size() const { return a.size(); }
  void clear();
  void resize(std::size_t n);
  void reserve(std::size_t n);

  /// Every member with its checkpoint name, in checkpoint order.
  static constexpr auto fields() {
    using S = SubContactArrays;
    return std::tuple{field("a", &S::a),
                      field("b", &S::b),
                      field("feature", &S::feature),
                      field("type", &S::type),
                      field("point", &S::point),
                      field("normal", &S::normal),
                      field("area", &S::area),
                      field("overlap", &S::overlap),
                      field("history", &S::history),
                      field("force", &S::force),
                      field("normal_force", &S::normal_force),
                      field("elastic", &S::elastic),
                      field("events", &S::events),
                      field("normal_margin", &S::normal_margin),
                      field("drift", &S::drift)};
  }
};
static_assert(covers_struct<SubContactArrays>(),
              "a member of SubContactArrays is not in SubContactArrays::fields(): list it there");

/// The per-sub-contact flags of the step that a checkpoint restores beside the list (SubContactArrays), in key
/// order: the normal of the previous step, new (no shear increment yet), kept without re-detection.
struct SlotState {
  std::vector<Vec3> normal_old;
  std::vector<std::uint8_t> fresh, keep;
  static constexpr auto fields() {
    return std::tuple{field("normal_old", &SlotState::normal_old), field("fresh", &SlotState::fresh),
                      field("keep", &SlotState::keep)};
  }
};
static_assert(covers_struct<SlotState>(), "a member of SlotState is not in SlotState::fields(): list it there");

/// The area a detected sub-contact represents [m^2]: its own, or joints::point_contact_area for a point-like one.
class SubContactArea {
 public:
  SubContactArea(const World& world, double point_contact_area_fraction);
  double operator()(const contact::Manifold& m, const contact::SubContact& sc) const;

 private:
  double fraction_;
  std::vector<double> volume_;      // per block [m^3]
  std::vector<double> point_area_;  // per block: point-contact area against an equal block [m^2] (0 = compute)
};

class SubContactStore {
 public:
  /// `split_layout`: compactions store the approach rule's pairs after the others.
  SubContactStore(const World& world, double point_contact_area_fraction, bool split_layout);

  // ---- the list ----
  /// Every sub-contact, sorted by key (a copy in key order while the storage is not).
  const SubContactArrays& sub_contacts() const;
  /// Sub-contacts in the list (the storage may be larger).
  std::size_t live() const { return live_; }
  /// True if the storage holds the approach rule's pairs after the others (the last compaction split it, and no
  /// rebuild has come since).
  bool split() const { return split_; }
  /// The next sub_contacts() copies the storage again (call when any slot may have changed).
  void invalidate_view() { view_valid_ = false; }

  // ---- the storage (slots, holes included) ----
  SubContactArrays& slots() { return current_; }
  const SubContactArrays& slots() const { return current_; }
  /// Per slot: the normal of the previous step; new this step (no shear increment yet); kept from the previous
  /// step without re-detection (advanced by the rigid motion).
  HugePageVector<Vec3>& normal_old() { return normal_old_; }
  HugePageVector<std::uint8_t>& fresh() { return fresh_; }
  HugePageVector<std::uint8_t>& keep() { return keep_; }
  const HugePageVector<std::uint8_t>& keep() const { return keep_; }
  /// Per slot, valid for the slots of this step's detection (0 for a new one): the area [m^2] and the elastic
  /// energy [J] of the previous step (the law pass books what a change of area puts into the springs).
  HugePageVector<double>& area_old() { return area_old_; }
  HugePageVector<double>& elastic_old() { return elastic_old_; }
  /// Per slot: the law (ContactLaws index) and the reduced mass m_a m_b / (m_a + m_b) (inertial) [kg]; valid
  /// while !layout_changed().
  const HugePageVector<int>& law_of() const { return law_of_; }
  const HugePageVector<double>& effective_mass() const { return effective_mass_; }
  /// Per slot, set by the last law pass: 1 = its re-detection test (margin or approach rule) is exceeded; valid
  /// while tested().
  HugePageVector<std::uint8_t>& exceeded() { return exceeded_; }
  const HugePageVector<std::uint8_t>& exceeded() const { return exceeded_; }
  bool tested() const { return exceeded_valid_; }
  void set_tested(bool valid) { exceeded_valid_ = valid; }

  // ---- the pairs ----
  std::size_t pair_begin(std::size_t k) const { return pair_begin_[k]; }
  std::uint32_t pair_count(std::size_t k) const { return pair_count_[k]; }
  const std::size_t* pair_begins() const { return pair_begin_.data(); }
  const std::uint32_t* pair_counts() const { return pair_count_.data(); }
  std::size_t pair_total() const { return pair_count_.size(); }
  /// Energy-sum chunk c (sub-contacts kEnergyChunk c ... of the list in key order) starts at (pair, offset in it).
  const std::array<std::size_t, 2>* chunk_starts() const { return chunk_start_.data(); }
  /// The pair ranges refer to the broad phase's pairs of the last detection (set by every detection and by a
  /// restart, see import).
  bool pair_index_valid() const { return pair_index_valid_; }
  /// The sub-contact list changed since the per-slot constants and the pair rules were last indexed.
  bool layout_changed() const { return layout_changed_; }
  /// The law pass's rule of pair k, valid while rules_valid().
  std::uint8_t pair_rule(std::size_t k) const { return pair_rule_[k]; }
  const std::uint8_t* pair_rules() const { return pair_rule_.data(); }
  bool rules_valid() const { return pair_rule_valid_ && pair_rule_.size() == pair_count_.size(); }
  void set_pair_rule(std::size_t k, std::uint8_t rule) { pair_rule_[k] = rule; }
  void resize_rules() { pair_rule_.resize(pair_count_.size()); }
  void set_rules_valid() { pair_rule_valid_ = true; }

  // ---- writing a detection ----
  /// Rebuilds the list in key order for the broad phase's `pairs`: the pairs `kept` (per pair: 1 = not
  /// re-detected) keep their sub-contacts, the detected ones get their manifolds' (the histories carried over by
  /// feature). Invalidates the per-slot constants and the pair rules (layout_changed()).
  void rebuild(const std::vector<contact::BodyPair>& pairs, const std::vector<std::uint8_t>& kept,
               const ContactDetector& detector);
  /// Maps the pair ranges onto the broad phase's new pair list (a dropped pair's slots become holes, its springs'
  /// energy is booked; a new pair starts empty). The caller rebuilds the pair rules.
  void reindex(const std::vector<contact::BodyPair>& pairs);
  /// True if the ranges refer to `pairs`.
  bool indexed_for(const std::vector<contact::BodyPair>& pairs) const { return pairs == indexed_pairs_; }
  /// Writes the new sub-contacts of the pairs `detected` (indices into `pairs`, ascending) over their ranges, or at
  /// the end of the storage for a pair with more than before; the other sub-contacts stay where they are. Same
  /// list in key order, histories and flags as a rebuild. The caller updates the rules of the detected pairs.
  void write_pairs(const World& world, const ContactLaws& laws, const std::vector<contact::BodyPair>& pairs,
                   const std::vector<std::size_t>& detected, const ContactDetector& detector);
  /// pair ranges from the sorted sub-contact list and the broad phase's `pairs`; false if a sub-contact's pair is
  /// not a candidate pair.
  bool build_pair_index(const std::vector<contact::BodyPair>& pairs);
  /// The per-slot laws and reduced masses of the current list (`pairs`: the broad phase's); layout_changed() false.
  void index_slots(const World& world, const ContactLaws& laws, const std::vector<contact::BodyPair>& pairs);
  /// The change of the springs' elastic energy booked by the writes since the last take (sub-contacts that
  /// vanished loaded) [J]; resets it.
  double take_dropped_energy() {
    const double e = dropped_;
    dropped_ = 0.0;
    return e;
  }
  double dropped_energy() const { return dropped_; }

  // ---- checkpoint / restart ----
  /// The flags of the list in key order.
  SlotState export_slot_state() const;
  /// Restores a list in key order with its flags; then build_pair_index() against the restored broad phase.
  void import(const SubContactArrays& list, const SlotState& flags);

 private:
  /// The previous sub-contacts of a re-detected pair, in feature order: the merge source of write_detected.
  struct Slots {
    const std::uint64_t* feature;
    const Vec3* normal;
    const joints::ContactHistory* history;
    const double* area;     ///< [m^2]
    const double* elastic;  ///< elastic energy of the last step [J]
    std::size_t count;
  };
  /// Writes the sub-contacts of manifold `m` in feature order at slots s, s + 1, ... (geometry, fresh history or
  /// the one of the same feature in `old`, previous normal and area, fresh and keep flags); returns the slot after
  /// the last. The elastic energy of the old sub-contacts whose feature is gone is taken out of the springs.
  std::size_t write_detected(const contact::Manifold& m, const Slots& old, std::size_t s);
  /// True if the features of `m` in feature order (left in detected_order_) are those at slots begin, ...
  bool same_features(const contact::Manifold& m, std::size_t begin);
  /// write_detected() for a pair whose features are unchanged (same_features()): geometry only.
  void write_geometry(const contact::Manifold& m, std::size_t begin);
  /// Slot s takes the detected geometry of sub-contact sc of m (type, point, normal, area, overlap, normal
  /// margin; drift restarts at 0); the key and the history are the caller's.
  void write_sub_contact_geometry(const contact::Manifold& m, const contact::SubContact& sc, std::size_t s);
  /// Rewrites the storage without holes: in key order, or with `split` the approach rule's pairs after all
  /// others (each group in pair order; see the definition).
  void compact(bool split);
  /// Capacity for a list of `count` sub-contacts in both buffers, pages touched (see the definition).
  void reserve_storage(std::size_t count);
  /// chunk_start_ from the pair ranges.
  void index_chunks();
  /// Calls copy(from, count, to) for the runs of storage slots that hold the ranges of consecutive pairs of
  /// those `in(k)` selects, in pair order; `to` is the run's first position in the destination, counted from
  /// `to`. Returns the position after the last.
  template <class In, class Copy>
  std::size_t for_each_run(In&& in, std::size_t to, Copy&& copy) const;
  /// The slots detected by the last detection are kept from now on (keep 1, fresh 0, their normal the previous).
  void keep_touched();

  SubContactArea area_;
  bool splits_;  // compactions split the layout
  SubContactArrays current_, previous_;
  HugePageVector<Vec3> normal_old_;
  HugePageVector<double> area_old_, elastic_old_;
  HugePageVector<std::uint8_t> fresh_, keep_;
  HugePageVector<int> law_of_;
  HugePageVector<double> effective_mass_;
  HugePageVector<std::uint8_t> exceeded_;
  bool exceeded_valid_ = false;
  std::vector<std::size_t> pair_begin_;
  std::vector<std::uint32_t> pair_count_;
  std::vector<contact::BodyPair> indexed_pairs_;  // the pair list pair_begin_ refers to
  std::vector<std::uint8_t> pair_rule_;
  bool pair_rule_valid_ = false;
  std::size_t live_ = 0;        // sub-contacts in the list (current_ may be larger)
  bool compact_ = true;         // current_ is the list in key order
  bool split_ = false;          // split()
  bool split_pending_ = false;  // the list was rebuilt in key order; the next write_pairs() splits it
  bool pair_index_valid_ = false;
  bool layout_changed_ = true;
  std::vector<std::array<std::size_t, 2>> chunk_start_;
  mutable SubContactArrays view_;  // the list in key order while !compact_ (sub_contacts())
  mutable bool view_valid_ = false;
  std::vector<std::array<std::size_t, 2>> touched_;  // slot ranges detected by the last detection (keep_ = 0)
  double dropped_ = 0.0;                             // take_dropped_energy() [J]
  // scratch of the re-detections and compactions (kept to avoid allocations)
  HugePageVector<Vec3> previous_normal_old_;
  HugePageVector<int> previous_law_of_;
  HugePageVector<double> previous_effective_mass_;
  HugePageVector<std::uint8_t> previous_fresh_, previous_keep_;
  std::vector<int> detected_order_;
  std::vector<std::uint64_t> old_feature_;
  std::vector<Vec3> old_normal_;
  std::vector<joints::ContactHistory> old_history_;
  std::vector<double> old_area_, old_elastic_;
};

/// Reduced (inertial) mass of a pair [kg]: m_a m_b / (m_a + m_b), or the free block's mass against a fixed one.
double pair_effective_mass(const World& world, BodyId a, BodyId b);

}  // namespace talus::engine
