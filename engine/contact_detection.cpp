#include "engine/contact_detection.hpp"

#include <algorithm>

namespace talus::engine {

ContactDetector::ContactDetector(const World& world, const contact::ContactSettings& settings)
    : narrow_settings_(settings.narrow) {
  const int n = world.body_count();
  local_.reserve(static_cast<std::size_t>(n));
  for (BodyId i = 0; i < n; ++i)
    local_.emplace_back(contact::ConvexPolyhedron::from_block(world.local_shape(i), Vec3::Zero()));
  posed_ = local_;
  bounds_.resize(static_cast<std::size_t>(n));
  broad_ = contact::make_broad_phase(settings.broad);
  narrow_.assign(static_cast<std::size_t>(std::max(1, omp_get_max_threads())), contact::NarrowPhase(narrow_settings_));
  posed_position_.resize(static_cast<std::size_t>(n));
  posed_orientation_.resize(static_cast<std::size_t>(n));
  posed_valid_.assign(static_cast<std::size_t>(n), 0);
}

void ContactDetector::set_simd_lanes(int lanes) {
  if (narrow_settings_.simd_lanes == lanes) return;
  narrow_settings_.simd_lanes = lanes;
  for (contact::NarrowPhase& np : narrow_) np.set_simd_lanes(lanes);
}

void ContactDetector::fit_threads() {
  if (narrow_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    narrow_.resize(static_cast<std::size_t>(omp_get_max_threads()), contact::NarrowPhase(narrow_settings_));
}

void ContactDetector::pose(const World& world, BodyId i) {
  const contact::Pose pose{world.position(i), world.orientation(i)};
  // A block whose pose is bitwise the one it was last posed at (a fixed block at rest) keeps its
  // posed shape and bounds; the others are posed into the storage of their previous posed shape.
  const std::size_t u = static_cast<std::size_t>(i);
  if (!posed_valid_[u] || !(posed_position_[u] == pose.position) ||
      !(posed_orientation_[u].coeffs() == pose.orientation.coeffs())) {
    const auto* local = std::get_if<contact::ConvexPolyhedron>(&local_[u]);
    auto* target = std::get_if<contact::ConvexPolyhedron>(&posed_[u]);
    if (local && target) local->pose_into(pose, *target);
    else posed_[u] = contact::posed(local_[u], pose);
    bounds_[u] = contact::bounds(posed_[u]);
    posed_position_[u] = pose.position;
    posed_orientation_[u] = pose.orientation;
    posed_valid_[u] = 1;
  }
}

void ContactDetector::pose_all(const World& world) {
  const int n = world.body_count();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (BodyId i = 0; i < n; ++i) pose(world, i);
}

void ContactDetector::update_broad_phase() {
  // Keep the bounds of each rebuild for checkpoints (a copy: bounds_ of a block whose pose did not change is
  // not rewritten at the next detection).
  if (broad_->update(bounds_)) rebuild_bounds_ = bounds_;
}

void ContactDetector::narrow_phase(const std::vector<std::size_t>& listed) {
  const std::vector<contact::BodyPair>& p = pairs();
  fit_threads();
  manifolds_.resize(p.size());
  hit_.resize(p.size());
  const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(listed.size());
#pragma omp parallel for schedule(dynamic, 64) if (r >= kParallelMin)
  for (std::ptrdiff_t q = 0; q < r; ++q) {
    const std::size_t k = listed[static_cast<std::size_t>(q)];
    contact::NarrowPhase& np = narrow_[static_cast<std::size_t>(omp_get_thread_num())];
    hit_[k] = np.detect(p[k].a, posed_[p[k].a], p[k].b, posed_[p[k].b], manifolds_[k]) ? 1 : 0;
  }
}

contact::NarrowPhaseCounters ContactDetector::counters() const {
  contact::NarrowPhaseCounters c;
  for (const contact::NarrowPhase& np : narrow_) c.add(np.counters());
  c.add(counters_offset_);
  return c;
}

void ContactDetector::restore(const std::vector<blocks::Aabb>& bounds, std::uint64_t rebuilds,
                              const contact::NarrowPhaseCounters& counters) {
  // The broad phase keeps Verlet boxes from its last rebuild: rebuilding it from the same bounds restores
  // the same boxes and pairs.
  broad_->invalidate();
  rebuild_bounds_ = bounds;
  if (!rebuild_bounds_.empty()) broad_->update(rebuild_bounds_);
  rebuilds_offset_ = static_cast<std::int64_t>(rebuilds) - static_cast<std::int64_t>(broad_->rebuilds());
  for (contact::NarrowPhase& np : narrow_) np.reset_counters();
  counters_offset_ = counters;
}

}  // namespace talus::engine
