#pragma once
/// Contact forces between the blocks of a World: the step stages broad phase -> narrow phase -> joint forces.
///
/// Every sub-contact of every manifold carries one joints::ContactHistory. Histories are kept in contiguous
/// arrays, one range of slots per broad-phase pair in feature order (so the list in key order (body a,
/// body b, feature id) is the pairs' ranges in pair order), and matched by feature to the new manifold of
/// each detected pair, so the shear history of a sub-contact persists across steps and pair-list rebuilds
/// as long as the same two features touch (contact/manifold.hpp, feature_id).
///
/// Geometry update: by default the narrow phase runs every step. With geometry_update_distance d > 0 it
/// runs only for the pairs of blocks that have moved (translation + rotation x bounding radius) by more
/// than d since their last detection; the other sub-contacts are advanced kinematically from the rigid
/// motion of their two blocks (overlap change = relative normal velocity x dt; the point moves with the mean motion),
/// as the explicit DEM codes update contacts incrementally. Pairs within 2 d are kept so no new contact
/// can be missed in between. The kept sub-contacts keep their type, normal and area weight: degenerate
/// contacts (gap 0 along edges and corners of blocks cut from one volume) are not re-classified as the
/// blocks settle, which could misplace load; therefore a pair is also re-detected as soon as the relative
/// motion of its two blocks since the pair's detection could exceed half its normal margin
/// (contact::Manifold::normal_margin): a tie of axes (edge and corner contacts at gap 0 of blocks cut from
/// one volume) is revisited as soon as the blocks move, a decisive face-face normal follows the d rule
/// (docs/engine.md, "Geometry update distance"). A pair whose sub-contacts all have area 0 under a law
/// without tension carries nothing until it could penetrate: it is re-detected only once it could have got
/// deeper along its normal than that allowance (the approach rule, docs/engine.md, "Inert pairs").
///
/// Forces: the joint law ([joint], joints::make_joint_law) gives F on block b at the sub-contact point (normal
/// force + shear force); block a receives -F. Viscous contact damping adds a dashpot of
/// zeta x critical damping of the sub-contact spring, c = 2 zeta sqrt(k m_ab) (k the law's tangent
/// stiffness [N/m], m_ab the reduced mass), on the normal and shear
/// relative velocities while the contact is closed (no shear dashpot while the sub-contact slips).
///
/// Parallel and deterministic: posing, narrow phase and the law run in OpenMP loops whose iterations
/// write only their own slots; per-body resultants are gathered per body over a list in sub-contact
/// order, and energy sums are taken in fixed chunks, so results do not depend on the thread count.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "contact/broad_phase.hpp"
#include "core/huge_pages.hpp"
#include "contact/manifold.hpp"
#include "contact/narrow_phase.hpp"
#include "contact/settings.hpp"
#include "contact/shape.hpp"
#include "joints/contact_state.hpp"
#include "joints/joint_law.hpp"
#include "joints/settings.hpp"
#include "engine/coulomb_kernel.hpp"
#include "engine/world.hpp"

namespace talus::engine {

struct ContactModelSettings {
  contact::ContactSettings detection;  ///< interaction ranges are raised to 2 x geometry_update_distance
  /// The joint law of every contact ([joint]); point-like sub-contacts (area weight 0) get the equivalent
  /// area joints::point_contact_area(V_a, V_b, joint.point_contact_area_fraction).
  joints::JointSettings joint;
  double contact_damping = 0.0;           ///< zeta, fraction of critical damping [-], in [0, 1]
  double geometry_update_distance = 0.0;  ///< see above [m]; 0 = narrow phase every step
  /// A kept pair is re-detected once 2 drift > normal margin + this x (r_a + r_b) [-]. The slack keeps
  /// rounding drift of blocks at rest from re-detecting every exact tie (margin 0) every step; a larger one
  /// re-detects the ties of a settling cut mass less often, at the price of up to this x (r_a + r_b) of
  /// relative motion along a frozen normal (docs/performance/engine.md, "Normal-margin tolerance").
  double normal_margin_tolerance = 1e-7;
  /// Joint settings per fracture (index = FractureId): [joint] with the fracture's joint-set overrides.
  /// A sub-contact whose feature on a (else on b) is a face of fracture f follows
  /// joints::make_joint_law(fracture_joint[f]), or joints::make_bridge_law(fracture_joint[f]) when that
  /// face's fracture_fraction < 1 (rock bridge). Every other sub-contact follows `joint`.
  std::vector<joints::JointSettings> fracture_joint;
  /// In-situ stress tensor [Pa], tension positive (compression < 0). When set, every sub-contact that
  /// exists at the first force evaluation starts with the joint stresses this tensor induces on its plane
  /// (joints::joint_stress_from_tensor, joints::set_initial_stress), instead of an unloaded spring.
  std::optional<Mat3> initial_stress;
  /// Step kept LinearCoulomb sub-contacts with the vector kernel where the CPU has one (engine/coulomb_kernel.hpp;
  /// bitwise the results of the scalar path); false forces the scalar path.
  bool simd = true;
  /// Lanes of that kernel: 0 = the widest the CPU runs (8 with AVX-512, else 4 with AVX2), with the 4-lane run
  /// form for whole face-face pairs; 4 or 8 = that one only (the scalar path where the CPU lacks it). The
  /// results do not depend on it.
  int simd_lanes = 0;
  /// Storage layout of the incremental path (geometry_update_distance > 0): the approach rule's pairs stored
  /// after all others (true), or the list in key order (false). The results do not depend on it; split, the law
  /// pass of a freshly cut 22^3 mass took 9.9 instead of 14.3 ms per step (docs/engine.md, "Split layout").
  bool split_layout = true;
};

/// State of the sub-contacts after the last compute(), one entry per sub-contact, sorted by key.
struct ContactModelState;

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
  /// For a pair under the approach rule (ContactModel::kept_by_approach): an upper bound of how much deeper
  /// it got along its normal since its detection [m] (signed); re-detected when overlap + drift exceeds
  /// normal_margin_tolerance (r_a + r_b) / 2.
  HugePageVector<double> drift;
  std::size_t size() const { return a.size(); }
  void clear();
  void resize(std::size_t n);
  void reserve(std::size_t n);
  /// Calls f(v) for every per-slot array v (one list of them for resize, reserve and the storage's room).
  template <class F>
  void for_each_array(F&& f) {
    f(a), f(b), f(feature), f(type), f(point), f(normal), f(area), f(overlap), f(history), f(force), f(normal_force);
    f(elastic), f(events), f(normal_margin), f(drift);
  }
};

class ContactModel : public Interactions {
 public:
  /// Builds the contact shapes of every block of `world` (blocks added later are not seen).
  /// Throws InputError for invalid law parameters or a block the contact layer cannot represent.
  ContactModel(const World& world, const ContactModelSettings& settings);

  void compute(World& world, double dt) override;
  double elastic_energy() const override { return elastic_; }
  double friction_dissipation() const override { return friction_; }
  double viscous_dissipation() const override { return viscous_; }
  double geometry_energy() const override { return geometry_; }
  double stiffness_scale() const override { return stiffness_scale_; }
  /// The settings it was built with (interaction ranges as raised by the constructor).
  const ContactModelSettings& settings() const { return settings_; }
  /// Replaces the joint laws by those of `joint` and `fracture_joint` (as ContactModelSettings), keeping
  /// every sub-contact and its history: the strength of an elastic phase (engine::run, ElasticFirst).
  /// The new laws must match the old ones in kind, stiffness and tension (so detection ranges, pair rules
  /// and the critical step stay valid); throws InputError otherwise.
  void replace_laws(const joints::JointSettings& joint, const std::vector<joints::JointSettings>& fracture_joint);

  /// Every sub-contact, sorted by key (a copy in key order while the storage is not, see pair_begin_).
  const SubContactArrays& sub_contacts() const;
  /// True if the storage holds the approach rule's pairs after the others (ContactModelSettings::split_layout:
  /// the last compaction split it, and no detection has rebuilt the list since).
  bool storage_split() const { return split_; }
  /// Sum of the narrow-phase counters of all threads.
  contact::NarrowPhaseCounters counters() const;
  std::uint64_t detections() const { return detections_; }
  std::uint64_t broad_phase_rebuilds() const {
    return broad_->rebuilds() + static_cast<std::uint64_t>(rebuilds_offset_);
  }
  /// Sub-contact steps done by the vector kernel (engine/coulomb_kernel.hpp) since construction.
  std::uint64_t vector_lanes() const { return vector_lanes_; }
  /// Sub-contacts that are slipping (kSlipping in the last step).
  std::size_t slipping_count() const;

 private:
  /// Narrow phase of the pairs with a moved block (full: all blocks posed, broad phase updated) or, when
  /// no block moved (full = false), of the pairs in redetect_ only.
  void detect(World& world, bool full);
  /// Margin re-detection of the pairs redetect_pairs_ (pair list unchanged): a pair's new sub-contacts
  /// are written over its range, or at the end of the storage if it has more than before; the other
  /// sub-contacts stay where they are. Same list in key order, histories and flags as a rebuild by detect().
  void redetect_in_place(World& world);
  /// Writes the new sub-contacts of the pairs `detected` (indices into broad_->pairs(), ascending; hit_ and
  /// manifolds_ hold their narrow-phase results) into the storage; see redetect_in_place().
  void write_pairs(World& world, const std::vector<std::size_t>& detected);
  /// True if the features of `m` in feature order (left in detected_order_) are those at slots begin, ...
  bool same_features(const contact::Manifold& m, std::size_t begin);
  /// write_detected() for a pair whose features are unchanged (same_features()): geometry only.
  void write_geometry(const contact::Manifold& m, std::size_t begin);
  /// Maps the pair ranges from indexed_pairs_ onto the broad phase's new pair list (a dropped pair's slots
  /// become holes, a new pair starts empty) and rebuilds the gather lists.
  void reindex_pairs(const World& world);
  /// Per-body gather lists of the broad phase's pairs.
  void index_gather(const World& world);
  /// Rewrites the storage without holes (current_ and the per-slot arrays): in key order, or with `split` the
  /// approach rule's pairs after all others (each group in pair order; see the definition).
  void compact(bool split);
  /// Capacity for a list of `count` sub-contacts in both buffers, pages touched (see the definition).
  void reserve_storage(std::size_t count);
  /// chunk_start_ from the pair ranges.
  void index_chunks();
  /// The previous sub-contacts of a re-detected pair, in feature order: the merge source of write_detected.
  struct Slots {
    const std::uint64_t* feature;
    const Vec3* normal;
    const joints::ContactHistory* history;
    const double* area;     ///< [m^2]
    const double* elastic;  ///< elastic energy of the last step [J]
    std::size_t count;
  };
  /// Writes the sub-contacts of manifold `m` in feature order at slots s, s + 1, ... (geometry, fresh
  /// history or the one of the same feature in `old`, previous normal and area, fresh and keep flags);
  /// returns the slot after the last. The elastic energy of the old sub-contacts whose feature is gone
  /// is taken out of the springs (geometry_step_).
  std::size_t write_detected(const contact::Manifold& m, const Slots& old, std::size_t s);
  /// Area of a new sub-contact [m^2]: its own, or joints::point_contact_area for a point-like one.
  double sub_contact_area(const contact::Manifold& m, const contact::SubContact& sc) const;
  /// Slot s takes the detected geometry of sub-contact sc of m (type, point, normal, area, overlap, normal
  /// margin; drift restarts at 0); the key and the history are the caller's.
  void write_sub_contact_geometry(const contact::Manifold& m, const contact::SubContact& sc, std::size_t s);
  /// pair_begin_ from the sorted sub-contact list and the broad phase's pairs; false if a sub-contact's
  /// pair is not a candidate pair.
  bool build_pair_index();
  void pose(const World& world, BodyId i);  // posed_ and bounds_ of block i at its current pose
  /// Calls copy(from, count, to) for the runs of storage slots that hold the ranges of consecutive pairs of
  /// those `in(k)` selects, in pair order; `to` is the run's first position in the destination, counted from
  /// `to`. Returns the position after the last.
  template <class In, class Copy>
  std::size_t for_each_run(In&& in, std::size_t to, Copy&& copy) const;
  /// Per-sub-contact constants (law index, reduced mass) and the per-body gather lists of the current
  /// sub-contact list; rebuilt only when the list changed (layout_changed_).
  void index_sub_contacts(const World& world);
  /// One pass over the sub-contacts: advances the geometry of those that follow the rigid motion (all
  /// when `advance_all`, else the kept ones), evaluates the laws and the dashpots, sums the energies.
  void evaluate_laws(const World& world, double dt, bool advance_all);
  /// True if pair k (index into broad_->pairs()) follows the approach rule (compute()): all its sub-contacts
  /// inert under a law that carries no tension, none deeper than tolerance (r_a + r_b) / 4 at detection.
  /// Law indices from law_of_, or (law_indexed false: a list restored from a checkpoint) from the features.
  bool kept_by_approach(const World& world, std::size_t k, bool law_indexed) const;
  /// pair_rule_ of pair k from the current list (law_of_ valid).
  std::uint8_t pair_rule(const World& world, std::size_t k) const;
  /// pair_rule_ of every pair and the gather's lists of every block; pair_rule_valid_ = true.
  void classify_pairs(const World& world);
  /// pair_rule_[k], and the gather's lists of the pair's two blocks if that changes whether it carries force.
  void classify_pair(const World& world, std::size_t k);
  /// True if the gather adds pair k's forces (pair_rule_ valid for k).
  bool gather_active(std::size_t k) const;
  /// The gather's list of block i (active_pairs_, body_active_) from pair_active_.
  void list_active(BodyId i);
  void gather(World& world);

  ContactModelSettings settings_;
  joints::JointLaw law_;
  std::vector<joints::JointLaw> laws_;          // [0] = law_, then per fracture: joint law, bridge law
  detail::CoulombTable coulomb_table_{{}};      // LinearCoulomb parameters of laws_ (the vector kernel)
  std::vector<std::uint8_t> law_uses_area_;     // per law of laws_: joints::uses_area
  std::vector<std::uint8_t> law_tension_free_;  // per law of laws_: an area law that never carries tension
  std::vector<std::vector<int>> face_law_;      // per block, per face: index into laws_
  int law_index(BodyId a, BodyId b, std::uint64_t feature) const;
  double stiffness_scale_ = 0.0;  // largest stiffness per area of the law [Pa/m]
  std::vector<contact::Shape> local_, posed_;
  std::vector<Vec3> posed_position_;  // pose of posed_[i] (skip re-posing an unmoved block)
  std::vector<Quat> posed_orientation_;
  std::vector<std::uint8_t> posed_valid_;
  std::vector<blocks::Aabb> bounds_;
  std::vector<double> volume_;  // per block [m^3] (point-contact area)
  std::unique_ptr<contact::BroadPhase> broad_;
  std::vector<contact::NarrowPhase> narrow_;  // one per thread
  std::vector<contact::Manifold> manifolds_;  // one per candidate pair
  std::vector<std::uint8_t> hit_;
  SubContactArrays current_, previous_;
  HugePageVector<Vec3> normal_old_;  // normal of the previous step, per sub-contact
  // Area and elastic energy of the previous step, per sub-contact, valid for the slots written by this
  // step's detection (0 for a new one): the law pass books the energy a change of area puts into the springs.
  HugePageVector<double> area_old_, elastic_old_;  // [m^2], [J]
  HugePageVector<std::uint8_t> fresh_;             // 1 = new this step (no shear increment yet)
  HugePageVector<std::uint8_t> keep_;              // 1 = kept from the previous step without re-detection
  std::vector<std::uint8_t> moved_;                // per block: moved beyond the update distance (re-detect its pairs)
  std::vector<contact::BodyPair> redetect_;        // pairs whose drift reached half their normal margin, sorted
  std::vector<std::size_t> redetect_pairs_;        // the same pairs as indices into broad_->pairs()
  std::vector<std::uint8_t> redetect_pair_;        // per broad-phase pair: in redetect_
  // Storage: the sub-contacts of pair k of broad_->pairs() are the slots [pair_begin_[k], pair_begin_[k] +
  // pair_count_[k]) of current_ and of the per-slot arrays (normal_old_, fresh_, keep_, law_of_,
  // effective_mass_), in feature order; the list in key order is the pairs' ranges in pair order (the pairs
  // are sorted by (a, b)). After a detection by detect() the ranges are consecutive (compact_); a margin
  // re-detection that changes a pair's count leaves holes (slots of no pair), removed by compact().
  // Valid while pair_index_valid_ (set by every detection and by import_state).
  std::vector<std::size_t> pair_begin_;
  std::vector<std::uint32_t> pair_count_;
  std::vector<contact::BodyPair> indexed_pairs_;  // the pair list pair_begin_ refers to
  std::vector<std::size_t> detected_pairs_;       // scratch of detect()
  std::size_t live_ = 0;                          // sub-contacts in the list (current_ may be larger)
  bool compact_ = true;                           // current_ is the list in key order
  bool split_ = false;                            // storage_split()
  bool split_pending_ = false;                    // the list was rebuilt in key order; the next write_pairs() splits it
  // Whether compactions split the layout: ContactModelSettings::split_layout, on the incremental path only.
  bool splits() const { return settings_.split_layout && settings_.geometry_update_distance > 0.0; }
  bool pair_index_valid_ = false;
  // Energy-sum chunk c (sub-contacts kChunk c ... of the list in key order) starts at (pair, offset in it).
  std::vector<std::array<std::size_t, 2>> chunk_start_;
  mutable SubContactArrays view_;  // the list in key order while !compact_ (sub_contacts())
  mutable bool view_valid_ = false;
  std::vector<std::array<std::size_t, 2>> touched_;  // slot ranges detected by the last detection (keep_ = 0)
  // scratch of the re-detections (kept to avoid allocations)
  HugePageVector<Vec3> previous_normal_old_;
  HugePageVector<int> previous_law_of_;
  std::vector<int> detected_order_;
  HugePageVector<double> previous_effective_mass_;
  std::vector<std::uint64_t> old_feature_;
  std::vector<Vec3> old_normal_;
  std::vector<joints::ContactHistory> old_history_;
  std::vector<double> old_area_, old_elastic_;
  HugePageVector<std::uint8_t> previous_fresh_, previous_keep_;
  std::vector<double> point_area_;  // per block: point-contact area against an equal block [m^2] (0 = compute)
  // Derived from the sub-contact list, valid while layout_changed_ is false (set by detect() and at
  // construction, so a model whose list was restored from a checkpoint rebuilds them at its first step):
  HugePageVector<int> law_of_;             // per sub-contact: index into laws_
  HugePageVector<double> effective_mass_;  // per sub-contact: m_a m_b / (m_a + m_b) (inertial) [kg]
  // per-body gather lists (CSR): the indices of the pairs that name the block, in pair order (so the
  // block's sub-contacts are visited in sub-contact order)
  std::vector<int> body_begin_, body_pairs_;
  // The gather's lists: per block i, at body_begin_[i], the body_active_[i] pairs of body_pairs_ that carry
  // force (not the approach rule's, not empty, not all inert), each as 2 k + 1 if i is the pair's b, else 2 k.
  // Without the pairs it skips, the gather has no unpredictable branch. Kept with pair_rule_.
  std::vector<int> active_pairs_, body_active_;
  std::vector<std::uint8_t> pair_active_;  // per pair: gather_active() when it was last classified
  bool layout_changed_ = true;
  // Per broad-phase pair, how the law pass steps it: kPairApproach = kept_by_approach (its drift is the approach
  // bound), kPairCoulomb = every sub-contact LinearCoulomb with an area (the vector kernel's while kept), else
  // kPairGeneral. Depends only on the pair's sub-contacts as detected (the geometry of inert ones is not
  // advanced), so it is set when they are written: for every pair by classify_pairs() after a rebuild or a new
  // pair list, for the detected ones by write_pairs().
  static constexpr std::uint8_t kPairGeneral = 0, kPairApproach = 1, kPairCoulomb = 2;
  std::vector<std::uint8_t> pair_rule_;
  std::vector<double> spin_reach_;  // per block, scratch of the law pass: |w| r [m/s]
  // The pairs of the approach rule, in pair order, with what the law pass reads of them (evaluate_laws); built
  // from pair_rule_ by the first law pass after a detection or a new classification.
  struct ApproachPair {
    double normal[3];   ///< of the first slot (all of the pair's) [-]
    double tolerance;   ///< normal_margin_tolerance (r_a + r_b) [m]
    std::size_t first;  ///< its first slot
    std::uint32_t count;
    BodyId a, b;
  };
  std::vector<ApproachPair> approach_;
  bool approach_valid_ = false;
  // detail::kResultantDoubles per 4 slots of the storage: the resultant of the forces of a pair of 4 slots from
  // slot s at record s / 4 (unique: no two such pairs share one), written by the law kernel for the pairs it
  // steps as one run and stamped with the law pass (resultant_stamp_). The gather reads a record of the current
  // pass instead of the pair's slots, and sums the slots of any other pair in the same order.
  HugePageVector<double> pair_resultant_;
  double resultant_stamp_ = 0.0;  // the number of law passes so far
  bool pair_rule_valid_ = false;
  // Per slot, set by the last law pass: 1 = its re-detection test (margin or approach rule) is exceeded.
  HugePageVector<std::uint8_t> exceeded_;
  bool exceeded_valid_ = false;
  std::vector<std::array<double, 4>> chunk_sums_;  // elastic, slip, viscous, geometry energy per fixed chunk [J]
  // detection bookkeeping
  std::vector<Vec3> detected_position_;
  std::vector<Quat> detected_orientation_;
  bool need_detection_ = true;
  bool first_evaluation_ = true;  // the in-situ stress is applied at the first evaluate_laws()
  std::uint64_t detections_ = 0;
  std::uint64_t vector_lanes_ = 0;
  double last_dt_ = 0.0;
  double elastic_ = 0.0, friction_ = 0.0, viscous_ = 0.0;
  /// Cumulative energy changes of the springs by geometry rather than work [J] (geometry_energy()), and
  /// the part of this step's detection booked before the law pass (sub-contacts that vanished loaded).
  double geometry_ = 0.0, geometry_step_ = 0.0;

 public:
  // ---- checkpoint / restart (docs/reliability.md) ----
  /// The state a checkpoint must hold to continue bit for bit (see ContactModelState).
  ContactModelState export_state() const;
  /// Restores an exported state into a model built for the same world; rebuilds the broad phase from the
  /// bounds of its last rebuild, so that it holds the same Verlet boxes and pair list. Throws InputError
  /// if the sizes do not match the world's blocks.
  void import_state(const ContactModelState& state);

 private:
  std::vector<blocks::Aabb> rebuild_bounds_;      // tight bounds given to the last broad-phase rebuild
  std::int64_t rebuilds_offset_ = 0;              // restored broad-phase rebuild count minus the live one
  contact::NarrowPhaseCounters counters_offset_;  // counters restored from a checkpoint
};

/// Everything of a ContactModel a checkpoint restores. Shapes, laws and the settings are rebuilt from the
/// case; per-step scratch (posed shapes, manifolds, torques, per-step dissipation, gather lists, moved
/// flags) is recomputed before it is read. The broad phase is restored by rebuilding it from
/// `broad_phase_bounds` (its pair list and Verlet boxes are a function of the bounds of its last rebuild).
/// A new ContactModel member that carries over between steps must be added here and in io/checkpoint.cpp.
struct ContactModelState {
  SubContactArrays current;                      ///< sub-contacts with their joints::ContactHistory
  std::vector<Vec3> normal_old;                  ///< per sub-contact
  std::vector<std::uint8_t> fresh, keep;         ///< per sub-contact
  std::vector<Vec3> detected_position;           ///< per block, at its last detection [m]
  std::vector<Quat> detected_orientation;        ///< per block, at its last detection
  std::vector<blocks::Aabb> broad_phase_bounds;  ///< bounds of the last broad-phase rebuild (empty: none yet)
  std::uint64_t broad_phase_rebuilds = 0;
  contact::NarrowPhaseCounters counters;
  bool need_detection = true, first_evaluation = true;
  std::uint64_t detections = 0;
  double last_dt = 0.0;                                 ///< [s]
  double elastic = 0.0, friction = 0.0, viscous = 0.0;  ///< [J]
  double geometry = 0.0;                                ///< ContactModel::geometry_energy() [J]
};

/// Builds a ContactModel for `world` and installs it (World::set_interactions); returns a pointer to it
/// (owned by the world) for inspection.
ContactModel* install_contacts(World& world, const ContactModelSettings& settings);

}  // namespace talus::engine
