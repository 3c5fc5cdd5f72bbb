#pragma once
/// The detection of a ContactModel: the contact shapes of the blocks posed at their current poses, the broad
/// phase and one narrow phase per thread, and the manifolds of the last detection (one per candidate pair).
/// Which pairs to detect is the DetectionSchedule's choice (engine/detection_schedule.hpp).
#include <cstdint>
#include <memory>
#include <vector>

#include <omp.h>

#include "contact/broad_phase.hpp"
#include "contact/manifold.hpp"
#include "contact/narrow_phase.hpp"
#include "contact/settings.hpp"
#include "contact/shape.hpp"
#include "engine/world.hpp"

namespace talus::engine {

class ContactDetector {
 public:
  /// The contact shapes of every block of `world` (blocks added later are not seen).
  ContactDetector(const World& world, const contact::ContactSettings& settings);

  /// The SIMD setting of the narrow phases (World::simd_lanes).
  void set_simd_lanes(int lanes);
  /// Poses block i at its current pose (posed shape and bounds); a block whose pose is bitwise the one it was
  /// last posed at keeps them.
  void pose(const World& world, BodyId i);
  /// Poses every block (in parallel).
  void pose_all(const World& world);
  /// Updates the broad phase with the current bounds; keeps the bounds of a rebuild for checkpoints.
  void update_broad_phase();
  /// The broad phase's candidate pairs, sorted by (a, b).
  const std::vector<contact::BodyPair>& pairs() const { return broad_->pairs(); }
  /// Narrow phase of the pairs k of pairs() for which detect(k) (in parallel); the others have no contact.
  template <class Detect>
  void narrow_phase(Detect&& detect);
  /// Narrow phase of the pairs `listed` (indices into pairs()); the others keep their results.
  void narrow_phase(const std::vector<std::size_t>& listed);
  /// The result of the last narrow phase of pair k: in contact, and its manifold.
  bool hit(std::size_t k) const { return hit_[k] != 0; }
  const contact::Manifold& manifold(std::size_t k) const { return manifolds_[k]; }

  /// Sum of the narrow-phase counters of all threads.
  contact::NarrowPhaseCounters counters() const;
  std::uint64_t broad_phase_rebuilds() const {
    return broad_->rebuilds() + static_cast<std::uint64_t>(rebuilds_offset_);
  }

  // ---- checkpoint / restart ----
  /// The tight bounds given to the last broad-phase rebuild (empty: none yet).
  const std::vector<blocks::Aabb>& rebuild_bounds() const { return rebuild_bounds_; }
  /// Rebuilds the broad phase from `bounds` (the same Verlet boxes and pair list as the run that saved them)
  /// and restores the counters.
  void restore(const std::vector<blocks::Aabb>& bounds, std::uint64_t rebuilds,
               const contact::NarrowPhaseCounters& counters);

 private:
  void fit_threads();  // one narrow phase per OpenMP thread
  contact::NarrowPhaseSettings narrow_settings_;
  std::vector<contact::Shape> local_, posed_;
  std::vector<Vec3> posed_position_;  // pose of posed_[i] (skip re-posing an unmoved block)
  std::vector<Quat> posed_orientation_;
  std::vector<std::uint8_t> posed_valid_;
  std::vector<blocks::Aabb> bounds_;
  std::unique_ptr<contact::BroadPhase> broad_;
  std::vector<contact::NarrowPhase> narrow_;  // one per thread
  std::vector<contact::Manifold> manifolds_;  // one per candidate pair
  std::vector<std::uint8_t> hit_;
  std::vector<blocks::Aabb> rebuild_bounds_;      // tight bounds given to the last broad-phase rebuild
  std::int64_t rebuilds_offset_ = 0;              // restored broad-phase rebuild count minus the live one
  contact::NarrowPhaseCounters counters_offset_;  // counters restored from a checkpoint
};

/// Loops shorter than this run on one thread: a parallel region costs more than it saves, and on a loaded
/// machine a barrier can wait for a descheduled thread for a whole time slice.
inline constexpr std::ptrdiff_t kParallelMin = 256;

template <class Detect>
void ContactDetector::narrow_phase(Detect&& detect) {
  const std::vector<contact::BodyPair>& p = pairs();
  fit_threads();
  manifolds_.resize(p.size());
  hit_.assign(p.size(), 0);
#pragma omp parallel for schedule(dynamic, 64) if (static_cast <std::ptrdiff_t>(p.size()) >= kParallelMin)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(p.size()); ++k) {
    const std::size_t u = static_cast<std::size_t>(k);
    if (!detect(u)) continue;
    contact::NarrowPhase& np = narrow_[static_cast<std::size_t>(omp_get_thread_num())];
    hit_[u] = np.detect(p[u].a, posed_[p[u].a], p[u].b, posed_[p[u].b], manifolds_[u]) ? 1 : 0;
  }
}

}  // namespace talus::engine
