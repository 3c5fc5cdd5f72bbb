#pragma once
/// Contact forces between the blocks of a World: the step stages broad phase -> narrow phase -> list -> joint
/// forces -> gather (docs/architecture.md). ContactModel runs them over the parts that own their data:
///   ContactLaws        the joint laws and their traits (engine/contact_laws.hpp)
///   ContactDetector    shapes, poses, broad and narrow phase, manifolds (engine/contact_detection.hpp)
///   DetectionSchedule  when to re-detect which pairs: the moved, margin and approach rules
///                      (engine/detection_schedule.hpp)
///   SubContactStore    the per-sub-contact arrays, the pair ranges, compaction and the split layout, the writing of
///                      detected manifolds (engine/sub_contact_store.hpp)
///   LawPass            the relative-motion update, the laws and dashpots, the energies (engine/law_pass.hpp)
///   ContactGather      the per-body sums (engine/contact_gather.hpp)
/// and checkpoints their state (ContactModelState).
///
/// Parallel and deterministic: posing, narrow phase and the law pass run in OpenMP loops whose iterations write
/// only their own slots; per-body resultants are gathered per body over a list in sub-contact order, and energy
/// sums are taken in fixed chunks, so results do not depend on the thread count.
#include <cstdint>
#include <vector>

#include "contact/narrow_phase.hpp"
#include "engine/contact_detection.hpp"
#include "engine/contact_gather.hpp"
#include "engine/contact_laws.hpp"
#include "engine/contact_settings.hpp"
#include "engine/detection_schedule.hpp"
#include "engine/law_pass.hpp"
#include "engine/sub_contact_store.hpp"
#include "engine/world.hpp"

namespace talus::engine {

/// State of the sub-contacts after the last compute(), one entry per sub-contact, sorted by key.
struct ContactModelState;

class ContactModel : public Interactions {
 public:
  /// Builds the laws and the contact shapes of every block of `world` (blocks added later are not seen).
  /// Throws InputError for invalid law parameters or settings, or a block the contact layer cannot represent.
  ContactModel(const World& world, const ContactModelSettings& settings);

  void compute(World& world, double dt) override;
  double elastic_energy() const override { return law_pass_.elastic(); }
  double friction_dissipation() const override { return law_pass_.friction(); }
  double viscous_dissipation() const override { return law_pass_.viscous(); }
  double geometry_energy() const override { return law_pass_.geometry(); }
  double stiffness_scale() const override { return laws_.stiffness_scale(); }
  /// The settings it was built with (interaction ranges as raised by the constructor).
  const ContactModelSettings& settings() const { return settings_; }
  /// Replaces the joint laws by those of `joint` and `fracture_joint` (as ContactModelSettings), keeping
  /// every sub-contact and its history: the strength of an elastic phase (engine::run, ElasticFirst).
  /// The new laws must match the old ones in kind, stiffness and tension (so detection ranges, pair rules
  /// and the critical step stay valid); throws InputError otherwise.
  void replace_laws(const joints::JointSettings& joint, const std::vector<joints::JointSettings>& fracture_joint);

  /// Every sub-contact, sorted by key (a copy in key order while the storage is not).
  const SubContactArrays& sub_contacts() const { return store_.sub_contacts(); }
  /// True if the storage holds the approach rule's pairs after the others (ContactModelSettings::split_layout:
  /// the last compaction split it, and no detection has rebuilt the list since).
  bool storage_split() const { return store_.split(); }
  /// Sum of the narrow-phase counters of all threads.
  contact::NarrowPhaseCounters counters() const { return detector_.counters(); }
  std::uint64_t detections() const { return detections_; }
  std::uint64_t broad_phase_rebuilds() const { return detector_.broad_phase_rebuilds(); }
  /// Sub-contact steps done by the vector kernel (engine/contact_kernel.hpp) since construction.
  std::uint64_t vector_lanes() const { return law_pass_.vector_lanes(); }
  /// Sub-contacts that are slipping (kSlipping in the last step).
  std::size_t slipping_count() const;
  /// The opening of every sub-contact in sub_contacts() order, from its joint law (joints::opening): the normal
  /// closure that carries its normal stress and the part of it that shear dilation added [m], for the mechanical
  /// aperture b = b0 - closure + dilation of a flow model (docs/joints.md, "Opening of a joint").
  std::vector<joints::JointOpening> openings() const;

  // ---- checkpoint / restart (docs/reliability.md) ----
  /// The state a checkpoint must hold to continue bit for bit (see ContactModelState).
  ContactModelState export_state() const;
  /// Restores an exported state into a model built for the same world; rebuilds the broad phase from the
  /// bounds of its last rebuild, so that it holds the same Verlet boxes and pair list. Throws InputError
  /// if the sizes do not match the world's blocks.
  void import_state(const ContactModelState& state);

 private:
  /// Pose, broad phase (full) or the blocks of the flagged pairs (not full), narrow phase and the list.
  void detect(World& world, bool full);
  /// The store writes the detected pairs over their ranges; their rules follow.
  void write_pairs(World& world, const std::vector<std::size_t>& detected);
  /// The store's ranges onto the broad phase's new pair list, with the gather's lists and the rules.
  void reindex(const World& world);
  /// Per-slot constants, gather lists and pair rules of the current list (when it changed).
  void index_sub_contacts(const World& world);
  /// The rules of every pair and the gather's lists of every block.
  void classify_pairs(const World& world);
  /// Pair k's rule, and the gather's lists of its blocks if it changes whether it carries force.
  void classify_pair(const World& world, std::size_t k);
  /// Throws NumericalError if the store cannot index its list by the broad phase's pairs.
  void ensure_pair_index();

  ContactLaws laws_;
  ContactModelSettings settings_;  // with the interaction ranges raised (see the constructor)
  int bodies_;
  ContactDetector detector_;
  SubContactStore store_;
  DetectionSchedule schedule_;
  LawPass law_pass_;
  ContactGather gather_;
  std::uint64_t detections_ = 0;
  std::vector<std::size_t> detected_pairs_;  // scratch of detect()
};

/// Everything of a ContactModel a checkpoint restores. Shapes, laws and the settings are rebuilt from the
/// case; per-step scratch (posed shapes, manifolds, torques, per-step dissipation, gather lists, moved
/// flags) is recomputed before it is read. The broad phase is restored by rebuilding it from
/// `broad_phase_bounds` (its pair list and Verlet boxes are a function of the bounds of its last rebuild).
/// The arrays are field-listed structs (a new per-sub-contact or per-block field is declared there once); a new
/// scalar must be added here, in export_state/import_state and in io/checkpoint.cpp.
struct ContactModelState {
  SubContactArrays current;                      ///< sub-contacts with their joints::ContactHistory
  SlotState slots;                               ///< per sub-contact, in key order
  DetectedPoses detected;                        ///< per block, at its last detection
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
