#pragma once
/// The law pass of a ContactModel: one pass over the sub-contacts that advances the geometry of those that follow
/// the rigid motion of their blocks (overlap change = relative normal velocity x the last step, point moved with
/// the mean motion), evaluates their joint laws (joints::evaluate, or the law's vector form through
/// engine/contact_kernel.hpp) and the contact dashpots (joints/contact_damping.hpp), evaluates each sub-contact's
/// re-detection test, and sums the energies. Forces: the law gives F on block b at the sub-contact point; block a
/// receives -F.
///
/// How each sub-contact is stepped (named functions of the pass): by the scalar path (step_scalar); as inert, a
/// sub-contact of area 0 under an area law, whose drift alone advances (step_inert); in a batch of the vector
/// kernel, four or eight kept sub-contacts of a law with a vector form (step_batch); a whole face-face pair of
/// four by the kernel's run form, which also sums the pair's resultant (step_run); and the kept pairs of the
/// approach rule by a loop of their own over compact records (step_approach_pairs).
///
/// Deterministic: chunks of kEnergyChunk sub-contacts run in parallel, each writes only its own slots, and the
/// energies are summed per chunk in sub-contact order, then over the chunks in order.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/huge_pages.hpp"
#include "core/types.hpp"
#include "engine/contact_laws.hpp"
#include "engine/sub_contact_store.hpp"
#include "engine/world.hpp"

namespace talus::engine {

class LawPass {
 public:
  /// `contact_damping` zeta [-], the in-situ stress applied at the first pass, `tolerance`
  /// normal_margin_tolerance [-].
  LawPass(double contact_damping, std::optional<Mat3> initial_stress, double tolerance);

  /// One pass over the list of `store` (its rules valid) at step dt [s]; `advance_all`: every sub-contact follows
  /// the rigid motion (no detection this step), else only the kept ones.
  void run(const World& world, SubContactStore& store, const ContactLaws& laws, double dt, bool advance_all);
  /// The approach pairs' records are rebuilt at the next pass (after a detection or a new classification).
  void invalidate_approach() { approach_valid_ = false; }

  /// Elastic energy in the springs after the last pass [J].
  double elastic() const { return elastic_; }
  /// Cumulative frictional, viscous and contact-geometry energies [J] (Interactions).
  double friction() const { return friction_; }
  double viscous() const { return viscous_; }
  double geometry() const { return geometry_; }
  /// Sub-contact steps done by the vector kernel since construction.
  std::uint64_t vector_lanes() const { return vector_lanes_; }
  /// The pair resultants of the last pass (engine/contact_kernel_args.hpp) and its stamp, for the gather.
  const double* resultants() const { return pair_resultant_.data(); }
  double stamp() const { return resultant_stamp_; }

  // ---- checkpoint / restart ----
  struct State {
    bool first_evaluation = true;
    double last_dt = 0.0;                                                 ///< [s]
    double elastic = 0.0, friction = 0.0, viscous = 0.0, geometry = 0.0;  ///< [J]
  };
  State state() const { return {first_evaluation_, last_dt_, elastic_, friction_, viscous_, geometry_}; }
  void restore(const State& s);

 private:
  struct Frame;  // the arrays and constants of one pass
  struct Chunk;  // the energy rows of one chunk and its pending batch
  Frame frame(const World& world, SubContactStore& store, const ContactLaws& laws, double dt, bool advance_all);
  void step_chunk(const Frame& f, std::size_t c, std::uint64_t& vector_lanes);
  static void step_scalar(const Frame& f, Chunk& chunk, std::size_t s, std::size_t q);
  [[gnu::always_inline]] static inline void step_inert(const Frame& f, Chunk& chunk, std::size_t s, std::size_t q,
                                                       double& pair_drift, bool by_approach);
  [[gnu::always_inline]] static inline void step_batch(const Frame& f, Chunk& chunk, const std::size_t* slots,
                                                       const std::size_t* at, int count, std::uint64_t& vector_lanes);
  [[gnu::always_inline]] static inline void step_run(const Frame& f, Chunk& chunk, std::size_t first, std::size_t q,
                                                     bool whole_pair, std::uint64_t& vector_lanes);
  [[gnu::always_inline]] static inline void finish_lanes(const Frame& f, Chunk& chunk, const std::size_t* slots,
                                                         const std::size_t* at, int count, unsigned done,
                                                         const double* slip, std::uint64_t& vector_lanes);
  void step_approach_pairs(const Frame& f) const;
  /// The approach pairs' records from the store's rules (approach_).
  void index_approach(const World& world, const SubContactStore& store);
  void sum_energies(double dropped, bool book_geometry);

  double zeta_, tolerance_;
  std::optional<Mat3> initial_stress_;
  bool first_evaluation_ = true;  // the in-situ stress is applied at the first pass
  double last_dt_ = 0.0;
  double elastic_ = 0.0, friction_ = 0.0, viscous_ = 0.0;
  /// Cumulative energy changes of the springs by geometry rather than work [J] (geometry_energy()).
  double geometry_ = 0.0;
  std::uint64_t vector_lanes_ = 0;
  std::vector<std::array<double, 4>> chunk_sums_;  // elastic, slip, viscous, geometry energy per fixed chunk [J]
  std::vector<double> spin_reach_;                 // per block, |w| r [m/s]
  // The pairs of the approach rule, in pair order, with what the pass reads of them; built from the store's rules
  // by the first pass after a detection or a new classification.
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
  // steps as one run and stamped with the pass (resultant_stamp_). The gather reads a record of the current
  // pass instead of the pair's slots, and sums the slots of any other pair in the same order.
  HugePageVector<double> pair_resultant_;
  double resultant_stamp_ = 0.0;  // the number of passes so far
};

}  // namespace talus::engine
