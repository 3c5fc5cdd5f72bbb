#include "engine/detection_schedule.hpp"

#include <algorithm>

namespace talus::engine {

DetectionSchedule::DetectionSchedule(int bodies, double update_distance, double tolerance)
    : update_distance_(update_distance), tolerance_(tolerance) {
  detected_.position.resize(static_cast<std::size_t>(bodies));
  detected_.orientation.resize(static_cast<std::size_t>(bodies));
}

bool DetectionSchedule::flag_moved(const World& world) {
  const int n = world.body_count();
  const double d = update_distance_;
  moved_.assign(static_cast<std::size_t>(n), need_detection_ || d <= 0.0 ? 1 : 0);
  bool any = need_detection_ || d <= 0.0;
  if (!any)
    for (BodyId i = 0; i < n; ++i) {
      const double turn = 2.0 * (world.orientation(i) * detected_.orientation[i].conjugate()).vec().norm();
      if ((world.position(i) - detected_.position[i]).norm() + turn * world.radius(i) > d)
        moved_[static_cast<std::size_t>(i)] = 1, any = true;
    }
  redetect_.clear();
  redetect_pairs_.clear();
  return any;
}

void DetectionSchedule::flag_pairs(const World& world, const SubContactStore& store, const ContactLaws& laws,
                                   const std::vector<contact::BodyPair>& pairs) {
  const SubContactArrays& c = store.slots();
  const double* drift = c.drift.data();
  const double* margin = c.normal_margin.data();
  const double* overlap = c.overlap.data();
  // The law pass evaluated the test of each sub-contact where it advanced its drift (exceeded). After a restart
  // it is evaluated here, on the same values, with the rule of each pair from the restored list.
  const bool flags = store.rules_valid() && store.pair_total() == pairs.size();
  const bool tested = store.tested();
  const std::uint8_t* exceeded = store.exceeded().data();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::size_t begin = store.pair_begin(k), end = begin + store.pair_count(k);
    if (begin == end) continue;
    bool flagged = false;
    if (tested) {
      for (std::size_t s = begin; s < end && !flagged; ++s) flagged = exceeded[s] != 0;
    } else {
      const double tolerance = tolerance_ * (world.radius(pairs[k].a) + world.radius(pairs[k].b));
      if (flags ? store.pair_rule(k) == kPairApproach : kept_by_approach(world, store, laws, pairs, k, false)) {
        for (std::size_t s = begin; s < end && !flagged; ++s)
          flagged = approach_exceeded(overlap[s], drift[s], tolerance);
      } else {
        for (std::size_t s = begin; s < end && !flagged; ++s) flagged = margin_exceeded(drift[s], margin[s], tolerance);
      }
    }
    if (flagged) {
      redetect_.push_back(pairs[k]);
      redetect_pairs_.push_back(k);
    }
  }
}

const std::vector<std::uint8_t>& DetectionSchedule::kept_pairs(const std::vector<contact::BodyPair>& pairs) {
  kept_.resize(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const contact::BodyPair& p = pairs[k];
    kept_[k] = !moved_[static_cast<std::size_t>(p.a)] && !moved_[static_cast<std::size_t>(p.b)] &&
            !(!redetect_.empty() && std::binary_search(redetect_.begin(), redetect_.end(), p))
        ? 1
        : 0;
  }
  return kept_;
}

void DetectionSchedule::record_poses(const World& world) {
  for (BodyId i = 0; i < world.body_count(); ++i)
    if (moved_[static_cast<std::size_t>(i)]) {
      detected_.position[i] = world.position(i);
      detected_.orientation[i] = world.orientation(i);
    }
}

bool DetectionSchedule::kept_by_approach(const World& world, const SubContactStore& store, const ContactLaws& laws,
                                         const std::vector<contact::BodyPair>& pairs, std::size_t k,
                                         bool law_indexed) const {
  const std::size_t begin = store.pair_begin(k), end = begin + store.pair_count(k);
  if (begin == end) return false;
  const SubContactArrays& c = store.slots();
  const contact::BodyPair& p = pairs[k];
  const double reach = 0.25 * tolerance_ * (world.radius(p.a) + world.radius(p.b));
  for (std::size_t s = begin; s < end; ++s) {
    const int law = law_indexed ? store.law_of()[s] : laws.law_of(c.a[s], c.b[s], c.feature[s]);
    if (!laws.inert(c.area[s], law) || !laws.tension_free()[static_cast<std::size_t>(law)] || c.overlap[s] > reach)
      return false;
  }
  return true;
}

std::uint8_t DetectionSchedule::pair_rule(const World& world, const SubContactStore& store, const ContactLaws& laws,
                                          const std::vector<contact::BodyPair>& pairs, std::size_t k) const {
  if (kept_by_approach(world, store, laws, pairs, k, true)) return kPairApproach;
  const std::size_t begin = store.pair_begin(k), end = begin + store.pair_count(k);
  if (begin == end) return kPairGeneral;
  for (std::size_t s = begin; s < end; ++s) {
    const int law = store.law_of()[s];
    if (laws.inert(store.slots().area[s], law) || !laws.vector_kernel()[static_cast<std::size_t>(law)])
      return kPairGeneral;
  }
  return kPairVector;
}

void DetectionSchedule::restore(const DetectedPoses& poses, bool need_detection) {
  detected_ = poses;
  need_detection_ = need_detection;
}

}  // namespace talus::engine
