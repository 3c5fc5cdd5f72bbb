#include "engine/contacts.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Eigenvalues>
#include <omp.h>

#include "core/error.hpp"
#include "joints/point_contact.hpp"

namespace talus::engine {

namespace {

constexpr std::size_t kChunk = 1024;       // fixed chunk of the deterministic energy sums
constexpr std::size_t kHistoryAhead = 16;  // prefetch distance of the history records [slots]
/// Loops shorter than this run on one thread: a parallel region costs more than it saves, and on a
/// loaded machine a barrier can wait for a descheduled thread for a whole time slice.
constexpr std::ptrdiff_t kParallelMin = 256;

}  // namespace

namespace {

/// A sub-contact of area 0 under a law that scales with the area carries nothing (evaluate_laws): the law
/// pass skips its law and the gather its force. One definition for both, so that they cannot disagree.
inline bool is_inert(double area, std::uint8_t law_uses_area) { return area == 0.0 && law_uses_area != 0; }

// The re-detection tests of a kept sub-contact (compute()), `tolerance` = normal_margin_tolerance (r_a + r_b):
// the normal-margin rule (its drift bounds any relative displacement of the blocks) and the approach rule (its
// drift bounds how much deeper the pair got along its normal: re-detected once it could be tolerance / 2 deep).
inline bool margin_exceeded(double drift, double margin, double tolerance) { return 2.0 * drift > margin + tolerance; }
inline bool approach_exceeded(double overlap, double drift, double tolerance) {
  return overlap + drift > 0.5 * tolerance;
}

/// A new sub-contact first detected across a gap (interaction range > 0) was never in contact [overlap m,
/// radii r_a + r_b m]: it is not bonded and carries no in-situ stress.
inline bool born_across_gap(double overlap, double radii) { return overlap < -1e-12 * radii; }
constexpr std::uint32_t kNeverBonded = joints::kResidual | joints::kBrokenBridge;

/// True for a law that carries no tension in any state (an inert pair of it may be kept while it separates,
/// see ContactModel::kept_by_approach).
bool tension_free(const joints::JointLaw& law) {
  if (const auto* c = std::get_if<joints::LinearCoulomb>(&law))
    return c->params().tensile_strength == 0.0 && c->params().residual_tensile_strength == 0.0;
  return std::holds_alternative<joints::BartonBandis>(law) || std::holds_alternative<joints::ContinuouslyYielding>(law);
}

/// Reduced (inertial) mass of a pair [kg]: m_a m_b / (m_a + m_b), or the free block's mass against a fixed one.
double pair_effective_mass(const World& world, BodyId a, BodyId b) {
  const double ma = world.fixed(a) ? 0.0 : world.inertial_mass(a), mb = world.fixed(b) ? 0.0 : world.inertial_mass(b);
  return (ma > 0 && mb > 0) ? ma * mb / (ma + mb) : std::max(ma, mb);
}

/// Copies entries [from, from + count) of the per-slot arrays of `src` to `dst` at `to`; the law's outputs
/// (force, normal force, elastic energy, events) only if `outputs` (every evaluation rewrites them).
void copy_slots(const SubContactArrays& src, std::size_t from, std::size_t count, SubContactArrays& dst, std::size_t to,
                bool outputs) {
  const auto run = [&](const auto& x, auto& y) {
    std::copy(x.begin() + static_cast<std::ptrdiff_t>(from), x.begin() + static_cast<std::ptrdiff_t>(from + count),
              y.begin() + static_cast<std::ptrdiff_t>(to));
  };
  run(src.a, dst.a);
  run(src.b, dst.b);
  run(src.feature, dst.feature);
  run(src.type, dst.type);
  run(src.point, dst.point);
  run(src.normal, dst.normal);
  run(src.area, dst.area);
  run(src.overlap, dst.overlap);
  run(src.history, dst.history);
  run(src.normal_margin, dst.normal_margin);
  run(src.drift, dst.drift);
  if (!outputs) return;
  run(src.force, dst.force);
  run(src.normal_force, dst.normal_force);
  run(src.elastic, dst.elastic);
  run(src.events, dst.events);
}

}  // namespace

void SubContactArrays::clear() { resize(0); }

void SubContactArrays::reserve(std::size_t n) {
  for_each_array([n](auto& v) { v.reserve(n); });
}

void SubContactArrays::resize(std::size_t n) {
  for_each_array([n](auto& v) { v.resize(n); });
}

namespace {

/// Safety factor on the opening at which a bonded contact reaches its tensile strength (docs/engine.md).
constexpr double kTensionRangeFactor = 2.0;

/// Interaction range [m] that keeps a contact with tensile strength detected until it fails in tension:
/// kTensionRangeFactor x the largest (T + sigma_0) / kn over the laws in use, T the tensile strength, kn
/// the normal stiffness and sigma_0 the largest compression of the initial stress (which shifts the
/// opening at failure). A contact lost by detection earlier would drop its tension without failing.
double tension_interaction_range(const World& world, const ContactModelSettings& s) {
  double sigma0 = 0.0;
  if (s.initial_stress)
    sigma0 = std::max(0.0, -Eigen::SelfAdjointEigenSolver<Mat3>(*s.initial_stress).eigenvalues().minCoeff());
  double opening = 0.0;
  const auto joint_opening = [&](const joints::JointSettings& j) {
    if (j.model == "coulomb" && j.tensile_strength > 0)
      opening = std::max(opening, (j.tensile_strength + sigma0) / j.normal_stiffness);
  };
  joint_opening(s.joint);
  for (const joints::JointSettings& j : s.fracture_joint) joint_opening(j);
  // Bridge laws apply only to faces with fracture_fraction < 1.
  for (BodyId i = 0; i < world.body_count(); ++i)
    for (const blocks::Face& f : world.local_shape(i).faces()) {
      if (!f.on_rock_bridge() || f.fracture >= static_cast<int>(s.fracture_joint.size())) continue;
      const joints::JointSettings& j = s.fracture_joint[static_cast<std::size_t>(f.fracture)];
      if (j.bridge_tensile_strength > 0)
        opening = std::max(
            opening, (j.bridge_tensile_strength + sigma0) / j.bridge_normal_stiffness.value_or(j.normal_stiffness));
    }
  return kTensionRangeFactor * opening;
}

}  // namespace

ContactModel::ContactModel(const World& world, const ContactModelSettings& settings)
    : settings_(settings), law_(joints::make_joint_law(settings.joint)) {
  if (!(settings.contact_damping >= 0.0 && settings.contact_damping <= 1.0))
    throw InputError("contact damping must be in [0, 1], got " + std::to_string(settings.contact_damping));
  if (!(settings.geometry_update_distance >= 0.0) || !std::isfinite(settings.geometry_update_distance))
    throw InputError("geometry update distance must be finite and >= 0");
  if (!(settings.normal_margin_tolerance >= 0.0 && settings.normal_margin_tolerance <= 1e-2))
    throw InputError("normal margin tolerance must be in [0, 1e-2]");
  if (settings.simd_lanes != 0 && settings.simd_lanes != 4 && settings.simd_lanes != 8)
    throw InputError("simd lanes must be 0 (the widest), 4 or 8, got " + std::to_string(settings.simd_lanes));
  const double range = std::max({settings.detection.narrow.interaction_range, 2.0 * settings.geometry_update_distance,
                                 tension_interaction_range(world, settings)});
  settings_.detection.narrow.interaction_range = range;
  // The re-detection rule of a kept pair needs the margin of its normal (see compute()).
  settings_.detection.narrow.track_normal_margin = settings.geometry_update_distance > 0.0;
  settings_.detection.broad.interaction_range = std::max(settings.detection.broad.interaction_range, range);
  const int n = world.body_count();
  local_.reserve(n);
  for (BodyId i = 0; i < n; ++i) {
    local_.emplace_back(contact::ConvexPolyhedron::from_block(world.local_shape(i), Vec3::Zero()));
    volume_.push_back(world.local_shape(i).volume());
  }
  posed_ = local_;
  laws_.push_back(law_);
  for (const joints::JointSettings& j : settings.fracture_joint) {
    laws_.push_back(joints::make_joint_law(j));
    laws_.push_back(joints::make_bridge_law(j));
  }
  coulomb_table_ = detail::CoulombTable(laws_);
  for (const joints::JointLaw& l : laws_) {
    law_uses_area_.push_back(joints::uses_area(l) ? 1 : 0);
    law_tension_free_.push_back(joints::uses_area(l) && tension_free(l) ? 1 : 0);
  }
  const int fractures = static_cast<int>(settings.fracture_joint.size());
  face_law_.resize(static_cast<std::size_t>(n));
  for (BodyId i = 0; i < n; ++i)
    for (const blocks::Face& f : world.local_shape(i).faces())
      face_law_[static_cast<std::size_t>(i)].push_back(
          f.fracture >= 0 && f.fracture < fractures ? 1 + 2 * f.fracture + (f.on_rock_bridge() ? 1 : 0) : 0);
  // Stiffness per unit area at zero overlap and the nominal [joint] stiffnesses: the largest is the scale
  // of the critical time step.
  joints::ContactKinematics unit;
  unit.area = 1.0;
  const joints::ContactStiffness k0 = joints::stiffness(law_, unit, joints::ContactHistory{});
  stiffness_scale_ = std::max({k0.normal, k0.shear, settings.joint.normal_stiffness, settings.joint.shear_stiffness});
  for (const joints::JointLaw& l : laws_) {
    const joints::ContactStiffness kl = joints::stiffness(l, unit, joints::ContactHistory{});
    stiffness_scale_ = std::max({stiffness_scale_, kl.normal, kl.shear});
  }
  for (const joints::JointSettings& j : settings.fracture_joint)
    stiffness_scale_ = std::max({stiffness_scale_, j.normal_stiffness, j.shear_stiffness,
                                 j.model == "barton_bandis" ? j.bb_initial_normal_stiffness : 0.0});
  if (settings.joint.model == "barton_bandis")
    stiffness_scale_ = std::max(stiffness_scale_, settings.joint.bb_initial_normal_stiffness);
  bounds_.resize(n);
  broad_ = contact::make_broad_phase(settings_.detection.broad);
  narrow_.assign(static_cast<std::size_t>(std::max(1, omp_get_max_threads())),
                 contact::NarrowPhase(settings_.detection.narrow));
  detected_position_.resize(n);
  detected_orientation_.resize(n);
  posed_position_.resize(n);
  posed_orientation_.resize(n);
  posed_valid_.assign(static_cast<std::size_t>(n), 0);
  // Point-contact area of block i against a block at least as large; computed at detection (where a bad
  // fraction or volume throws) for the blocks where it is not defined.
  const double fraction = settings_.joint.point_contact_area_fraction;
  point_area_.assign(static_cast<std::size_t>(n), 0.0);
  if (fraction > 0.0 && fraction <= 1.0)
    for (BodyId i = 0; i < n; ++i)
      if (volume_[i] > 0.0 && std::isfinite(volume_[i]))
        point_area_[static_cast<std::size_t>(i)] = joints::point_contact_area(volume_[i], volume_[i], fraction);
}

int ContactModel::law_index(BodyId a, BodyId b, std::uint64_t feature) const {
  // feature id: a's (kind << 30 | index) in the high 32 bits, b's in the low 32 bits (contact/manifold.hpp).
  const auto face_of = [&](BodyId body, std::uint32_t half) {
    if ((half >> 30) != static_cast<std::uint32_t>(contact::FeatureKind::Face)) return -1;
    const std::vector<int>& laws = face_law_[static_cast<std::size_t>(body)];
    const std::uint32_t f = half & 0x3fffffffu;
    return f < laws.size() ? laws[f] : -1;
  };
  const int la = face_of(a, static_cast<std::uint32_t>(feature >> 32));
  if (la > 0) return la;
  const int lb = face_of(b, static_cast<std::uint32_t>(feature & 0xffffffffu));
  return lb > 0 ? lb : 0;
}

contact::NarrowPhaseCounters ContactModel::counters() const {
  contact::NarrowPhaseCounters c;
  for (const contact::NarrowPhase& np : narrow_) c.add(np.counters());
  c.add(counters_offset_);
  return c;
}

std::size_t ContactModel::slipping_count() const {
  const HugePageVector<std::uint8_t>& events = sub_contacts().events;
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [](std::uint8_t e) { return (e & joints::kSlipping) != 0; }));
}

template <class In, class Copy>
std::size_t ContactModel::for_each_run(In&& in, std::size_t to, Copy&& copy) const {
  // Consecutive pairs whose ranges follow each other in the storage (most of them: only the pairs moved to
  // the end, the holes and the groups of a split layout break the runs) are one copy: per pair, 20 small
  // copies cost more than the bytes.
  std::size_t from = 0, count = 0;
  for (std::size_t k = 0; k < pair_count_.size(); ++k) {
    if (pair_count_[k] == 0 || !in(k)) continue;
    if (count > 0 && pair_begin_[k] != from + count) {
      copy(from, count, to);
      to += count;
      count = 0;
    }
    if (count == 0) from = pair_begin_[k];
    count += pair_count_[k];
  }
  if (count > 0) copy(from, count, to);
  return to + count;
}

const SubContactArrays& ContactModel::sub_contacts() const {
  if (compact_) return current_;
  if (!view_valid_) {
    view_ = SubContactArrays{};
    view_.resize(live_);
    for_each_run([](std::size_t) { return true; }, 0,
                 [&](std::size_t from, std::size_t count, std::size_t to) {
                   copy_slots(current_, from, count, view_, to, true);
                 });
    view_valid_ = true;
  }
  return view_;
}

bool ContactModel::kept_by_approach(const World& world, std::size_t k, bool law_indexed) const {
  const std::size_t begin = pair_begin_[k], end = begin + pair_count_[k];
  if (begin == end) return false;
  const contact::BodyPair& p = broad_->pairs()[k];
  const double reach = 0.25 * settings_.normal_margin_tolerance * (world.radius(p.a) + world.radius(p.b));
  for (std::size_t s = begin; s < end; ++s) {
    const int law = law_indexed ? law_of_[s] : law_index(current_.a[s], current_.b[s], current_.feature[s]);
    if (!is_inert(current_.area[s], law_uses_area_[static_cast<std::size_t>(law)]) ||
        !law_tension_free_[static_cast<std::size_t>(law)] || current_.overlap[s] > reach)
      return false;
  }
  return true;
}

void ContactModel::compute(World& world, double dt) {
  const int n = world.body_count();
  if (n != static_cast<int>(local_.size()))
    throw NumericalError("contact model built for a different number of blocks");
  view_valid_ = false;
  // Which blocks have moved (or turned) by more than the update distance since their last detection?
  const double d = settings_.geometry_update_distance;
  moved_.assign(static_cast<std::size_t>(n), need_detection_ || d <= 0.0 ? 1 : 0);
  bool any = need_detection_ || d <= 0.0;
  if (!any)
    for (BodyId i = 0; i < n; ++i) {
      const double turn = 2.0 * (world.orientation(i) * detected_orientation_[i].conjugate()).vec().norm();
      if ((world.position(i) - detected_position_[i]).norm() + turn * world.radius(i) > d)
        moved_[static_cast<std::size_t>(i)] = 1, any = true;
    }
  // Pairs whose normal could have changed since their detection (drift beyond half the normal margin).
  redetect_.clear();
  redetect_pairs_.clear();
  if (!need_detection_ && d > 0.0) {
    if (!pair_index_valid_ && !build_pair_index())
      throw NumericalError("contact model: a sub-contact is not a candidate pair of the broad phase");
    const std::vector<contact::BodyPair>& pairs = broad_->pairs();
    const double* drift = current_.drift.data();
    const double* margin = current_.normal_margin.data();
    const double* overlap = current_.overlap.data();
    // The law pass evaluated the test of each sub-contact where it advanced its drift (exceeded_). After a
    // restart it is evaluated here, on the same values, with the rule of each pair from the restored list.
    const bool flags = pair_rule_valid_ && pair_rule_.size() == pairs.size();
    const bool tested = exceeded_valid_;
    const std::uint8_t* exceeded = exceeded_.data();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const std::size_t begin = pair_begin_[k], end = begin + pair_count_[k];
      if (begin == end) continue;
      bool flagged = false;
      if (tested) {
        for (std::size_t s = begin; s < end && !flagged; ++s) flagged = exceeded[s] != 0;
      } else {
        const double tolerance =
            settings_.normal_margin_tolerance * (world.radius(pairs[k].a) + world.radius(pairs[k].b));
        if (flags ? pair_rule_[k] == kPairApproach : kept_by_approach(world, k, false)) {
          for (std::size_t s = begin; s < end && !flagged; ++s)
            flagged = approach_exceeded(overlap[s], drift[s], tolerance);
        } else {
          for (std::size_t s = begin; s < end && !flagged; ++s)
            flagged = margin_exceeded(drift[s], margin[s], tolerance);
        }
      }
      if (flagged) {
        redetect_.push_back(pairs[k]);
        redetect_pairs_.push_back(k);
      }
    }
  }
  if (any) {
    detect(world, true);
    need_detection_ = false;
  } else if (!redetect_.empty()) {
    // No block has moved beyond d: the pair list still holds (interaction range 2 d); only the flagged
    // pairs are posed and re-detected.
    any = true;
    detect(world, false);
    need_detection_ = false;
  }
  if (layout_changed_) {
    Stopwatch sw;
    index_sub_contacts(world);
    world.stage_times().add("contacts.gather", sw.seconds());
  }
  {
    Stopwatch sw;
    // Without a detection every sub-contact follows the rigid motion; after one, only the kept ones.
    evaluate_laws(world, dt, !any);
    world.stage_times().add("contacts.joint_forces", sw.seconds());
  }
  {
    Stopwatch sw;
    gather(world);
    world.stage_times().add("contacts.gather", sw.seconds());
  }
  last_dt_ = dt;
}

void ContactModel::pose(const World& world, BodyId i) {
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

double ContactModel::sub_contact_area(const contact::Manifold& m, const contact::SubContact& sc) const {
  // Coplanar faces: the weight is the area, 0 where the polygon degenerated (continuous with the narrowing
  // strip it came from; an equivalent area there jumped the stiffness by orders of magnitude).
  if (sc.area > 0.0 || m.coplanar) return sc.area;
  const double pa = point_area_[static_cast<std::size_t>(m.a)], pb = point_area_[static_cast<std::size_t>(m.b)];
  // point_contact_area(V_a, V_b) is that of the smaller block (std::min: a unless V_b < V_a).
  if (pa > 0.0 && pb > 0.0) return volume_[m.b] < volume_[m.a] ? pb : pa;
  return joints::point_contact_area(volume_[m.a], volume_[m.b], settings_.joint.point_contact_area_fraction);
}

void ContactModel::write_sub_contact_geometry(const contact::Manifold& m, const contact::SubContact& sc,
                                              std::size_t s) {
  current_.type[s] = m.type;
  current_.point[s] = sc.point;
  current_.normal[s] = m.normal;
  current_.area[s] = sub_contact_area(m, sc);
  current_.overlap[s] = -sc.gap;
  current_.normal_margin[s] = m.normal_margin;
  current_.drift[s] = 0.0;
}

std::size_t ContactModel::write_detected(const contact::Manifold& m, const Slots& old, std::size_t s) {
  // Sub-contacts in feature order; the history of a feature the pair had before carries over.
  detected_order_.resize(m.points.size());
  std::iota(detected_order_.begin(), detected_order_.end(), 0);
  std::sort(detected_order_.begin(), detected_order_.end(),
            [&](int x, int y) { return m.points[x].feature < m.points[y].feature; });
  std::size_t j = 0;
  for (int idx : detected_order_) {
    const contact::SubContact& sc = m.points[static_cast<std::size_t>(idx)];
    current_.a[s] = m.a;
    current_.b[s] = m.b;
    current_.feature[s] = sc.feature;
    write_sub_contact_geometry(m, sc, s);
    // The springs of old features that are gone take their energy with them.
    for (; j < old.count && old.feature[j] < sc.feature; ++j) geometry_step_ -= old.elastic[j];
    if (j < old.count && old.feature[j] == sc.feature) {
      current_.history[s] = old.history[j];
      normal_old_[s] = old.normal[j];
      area_old_[s] = old.area[j];
      elastic_old_[s] = old.elastic[j];
      fresh_[s] = 0;
      ++j;
    } else {
      current_.history[s] = joints::ContactHistory{};
      normal_old_[s] = m.normal;
      area_old_[s] = 0.0;
      elastic_old_[s] = 0.0;
      fresh_[s] = 1;
    }
    keep_[s] = 0;
    ++s;
  }
  for (; j < old.count; ++j) geometry_step_ -= old.elastic[j];
  return s;
}

bool ContactModel::same_features(const contact::Manifold& m, std::size_t begin) {
  detected_order_.resize(m.points.size());
  std::iota(detected_order_.begin(), detected_order_.end(), 0);
  std::sort(detected_order_.begin(), detected_order_.end(),
            [&](int x, int y) { return m.points[x].feature < m.points[y].feature; });
  for (std::size_t i = 0; i < detected_order_.size(); ++i)
    if (m.points[static_cast<std::size_t>(detected_order_[i])].feature != current_.feature[begin + i]) return false;
  return true;
}

void ContactModel::write_geometry(const contact::Manifold& m, std::size_t s) {
  // What write_detected() writes when every feature matches the one at its slot (detected_order_ from
  // same_features()): the history stays, the previous normal is the slot's normal.
  for (int idx : detected_order_) {
    const contact::SubContact& sc = m.points[static_cast<std::size_t>(idx)];
    normal_old_[s] = current_.normal[s];
    area_old_[s] = current_.area[s];
    elastic_old_[s] = current_.elastic[s];
    write_sub_contact_geometry(m, sc, s);
    fresh_[s] = 0;
    keep_[s] = 0;
    ++s;
  }
}

bool ContactModel::build_pair_index() {
  const std::vector<contact::BodyPair>& pairs = broad_->pairs();
  const std::size_t m = current_.size();
  pair_begin_.resize(pairs.size());
  pair_count_.resize(pairs.size());
  std::size_t s = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pair_begin_[k] = s;
    while (s < m && current_.a[s] == pairs[k].a && current_.b[s] == pairs[k].b) ++s;
    pair_count_[k] = static_cast<std::uint32_t>(s - pair_begin_[k]);
  }
  live_ = m;
  compact_ = true;
  // The slots of the last detection are those it did not keep.
  touched_.clear();
  for (std::size_t t = 0; t < keep_.size(); ++t)
    if (!keep_[t]) {
      if (touched_.empty() || touched_.back()[1] != t) touched_.push_back({t, t});
      ++touched_.back()[1];
    }
  index_chunks();
  indexed_pairs_ = pairs;
  pair_index_valid_ = s == m;
  return pair_index_valid_;
}

void ContactModel::index_chunks() {
  // Chunk c of the energy sums starts at sub-contact kChunk c of the list in key order (pair order).
  chunk_start_.clear();
  std::size_t logical = 0;
  for (std::size_t k = 0; k < pair_count_.size(); ++k) {
    const std::size_t count = pair_count_[k];
    // Chunk boundaries in [logical, logical + count).
    for (std::size_t next = (logical + kChunk - 1) / kChunk * kChunk; next < logical + count; next += kChunk)
      chunk_start_.push_back({k, next - logical});
    logical += count;
  }
}

void ContactModel::compact(bool split) {
  reserve_storage(live_);  // the list has grown since the last full detection: room again, before the copy
  // Copy the list into the other buffer (with the per-slot arrays of the law pass): in key order, or split in
  // two groups, each in pair order: first the pairs that the law pass evaluates, then those of the approach
  // rule, whose slots it only advances the drift of. Interleaved, the approach pairs' slots (45 % of the slots
  // of a freshly cut mass, docs/performance/engine.md, session 13) sit between the evaluated ones in every
  // per-slot array, and the hardware prefetchers fetch them with the others. The law pass and the gather walk
  // the pairs in pair order whatever the layout, so the results do not depend on it.
  const bool by_rule = split && pair_rule_valid_ && pair_rule_.size() == pair_count_.size();
  const auto group = [&](std::size_t k) { return by_rule && pair_rule_[k] == kPairApproach ? 1 : 0; };
  previous_.resize(live_);
  previous_normal_old_.resize(live_);
  previous_law_of_.resize(live_);
  previous_effective_mass_.resize(live_);
  previous_fresh_.resize(live_);
  previous_keep_.resize(live_);
  const auto at = [](auto& v, std::size_t i) { return v.begin() + static_cast<std::ptrdiff_t>(i); };
  const auto copy = [&](std::size_t from, std::size_t n, std::size_t to) {
    copy_slots(current_, from, n, previous_, to, true);
    std::copy(at(normal_old_, from), at(normal_old_, from + n), at(previous_normal_old_, to));
    std::copy(at(law_of_, from), at(law_of_, from + n), at(previous_law_of_, to));
    std::copy(at(effective_mass_, from), at(effective_mass_, from + n), at(previous_effective_mass_, to));
    std::copy(at(fresh_, from), at(fresh_, from + n), at(previous_fresh_, to));
    std::copy(at(keep_, from), at(keep_, from + n), at(previous_keep_, to));
  };
  const std::size_t front = for_each_run([&](std::size_t k) { return group(k) == 0; }, 0, copy);
  if (by_rule) for_each_run([&](std::size_t k) { return group(k) == 1; }, front, copy);
  // The new ranges, group by group in pair order; the layout is the key order if they follow each other in pair
  // order (one group, or all pairs of the second after the last of the first).
  std::size_t to = 0;
  for (int g = 0; g < (by_rule ? 2 : 1); ++g)
    for (std::size_t k = 0; k < pair_count_.size(); ++k)
      if (group(k) == g) pair_begin_[k] = to, to += pair_count_[k];
  bool key_order = true;
  for (std::size_t k = 0, end = 0; k < pair_count_.size() && key_order; ++k) {
    if (pair_count_[k] == 0) continue;
    key_order = pair_begin_[k] == end;
    end = pair_begin_[k] + pair_count_[k];
  }
  std::swap(previous_, current_);
  std::swap(previous_normal_old_, normal_old_);
  std::swap(previous_law_of_, law_of_);
  std::swap(previous_effective_mass_, effective_mass_);
  std::swap(previous_fresh_, fresh_);
  std::swap(previous_keep_, keep_);
  compact_ = key_order;
  split_ = by_rule && to > front;
  touched_.clear();  // called only where the flags of the last detection were reset or are rewritten
}

void ContactModel::reserve_storage(std::size_t count) {
  // Between compactions the storage grows at its end (write_pairs, up to 1/32 of the list plus the pairs of
  // one detection), and compact() copies it into the other buffer. Both get that room here, at a full
  // detection, with their pages touched now: otherwise a growth past the capacity reallocates every array
  // (a copy of the list plus the page faults of the new one: twice in the RockMass 22^3 benchmark window,
  // 45-51 ms each), the first compaction writes into fresh memory, and the growing end faults in huge pages
  // (core/huge_pages.hpp) during the steps.
  // A quarter more than the list, renewed only once less than a sixteenth is left (growth between compactions
  // is at most 1/32 plus one detection's pairs).
  const std::size_t need = count + count / 16 + 4 * kChunk, room = count + count / 4 + 4 * kChunk;
  if (current_.history.capacity() >= need && previous_.history.capacity() >= need) return;
  // Capacity `room` with its pages touched, each array's size and contents unchanged.
  const auto touch = [room](auto& x) {
    const std::size_t size = x.size();
    x.reserve(room);
    x.resize(room);
    x.resize(size);
  };
  current_.for_each_array(touch);
  previous_.for_each_array(touch);
  touch(normal_old_), touch(area_old_), touch(elastic_old_), touch(effective_mass_), touch(law_of_), touch(fresh_);
  touch(keep_), touch(previous_normal_old_), touch(previous_effective_mass_), touch(previous_law_of_);
  touch(previous_fresh_), touch(previous_keep_);
}

void ContactModel::detect(World& world, bool full) {
  const int n = world.body_count();
  ++detections_;
  approach_valid_ = false;
  if (!full) {
    // Margin re-detections only: pose the blocks of the flagged pairs; the pair list is unchanged.
    Stopwatch sw;
    for (const contact::BodyPair& p : redetect_) {
      pose(world, p.a);
      pose(world, p.b);
    }
    world.stage_times().add("contacts.broad_phase", sw.seconds());
    if (pair_index_valid_ && !layout_changed_) {
      redetect_in_place(world);
      return;
    }
  } else {
    Stopwatch sw;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (BodyId i = 0; i < n; ++i) {
      pose(world, i);
      if (moved_[static_cast<std::size_t>(i)]) {
        detected_position_[i] = world.position(i);
        detected_orientation_[i] = world.orientation(i);
      }
    }
    // Keep the bounds of each rebuild for checkpoints (a copy: bounds_ of a block whose pose did not
    // change is not rewritten at the next detection).
    if (broad_->update(bounds_)) rebuild_bounds_ = bounds_;
    world.stage_times().add("contacts.broad_phase", sw.seconds());
  }
  const std::vector<contact::BodyPair>& pairs = broad_->pairs();
  if (narrow_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    narrow_.resize(static_cast<std::size_t>(omp_get_max_threads()), contact::NarrowPhase(settings_.detection.narrow));
  redetect_pair_.assign(pairs.size(), 0);
  if (!redetect_.empty())
    for (std::size_t k = 0; k < pairs.size(); ++k)
      redetect_pair_[k] = std::binary_search(redetect_.begin(), redetect_.end(), pairs[k]) ? 1 : 0;
  {
    Stopwatch sw;
    manifolds_.resize(pairs.size());
    hit_.assign(pairs.size(), 0);
#pragma omp parallel for schedule(dynamic, 64) if (static_cast <std::ptrdiff_t>(pairs.size()) >= kParallelMin)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(pairs.size()); ++k) {
      const contact::BodyPair& p = pairs[static_cast<std::size_t>(k)];
      if (world.fixed(p.a) && world.fixed(p.b)) continue;
      // A pair of two blocks that both stayed within the update distance keeps its sub-contacts.
      if (!moved_[static_cast<std::size_t>(p.a)] && !moved_[static_cast<std::size_t>(p.b)] &&
          !redetect_pair_[static_cast<std::size_t>(k)])
        continue;
      contact::NarrowPhase& np = narrow_[static_cast<std::size_t>(omp_get_thread_num())];
      hit_[static_cast<std::size_t>(k)] =
          np.detect(p.a, posed_[p.a], p.b, posed_[p.b], manifolds_[static_cast<std::size_t>(k)]) ? 1 : 0;
    }
    world.stage_times().add("contacts.narrow_phase", sw.seconds());
  }
  auto kept = [&](std::size_t k) {
    const contact::BodyPair& p = pairs[k];
    return !moved_[static_cast<std::size_t>(p.a)] && !moved_[static_cast<std::size_t>(p.b)] && !redetect_pair_[k];
  };
  // The storage is indexed by pairs: the detected pairs are written in place, as by a margin
  // re-detection; a pair the broad phase dropped leaves a hole, a new one starts empty.
  if (pair_index_valid_ && !layout_changed_) {
    if (pairs != indexed_pairs_) reindex_pairs(world);
    detected_pairs_.clear();
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (!kept(k)) detected_pairs_.push_back(k);
    write_pairs(world, detected_pairs_);
    return;
  }
  Stopwatch sw;
  if (!compact_) compact(false);  // the merge reads the previous list in key order
  // New sub-contact list in key order; histories carried over by a merge with the previous list.
  std::swap(previous_, current_);
  // Sub-contacts of the pairs that were not re-detected: their range in the previous list.
  auto previous_range = [&](std::size_t& j, const contact::BodyPair& p) {
    while (j < previous_.size() && (previous_.a[j] < p.a || (previous_.a[j] == p.a && previous_.b[j] < p.b))) ++j;
    std::size_t e = j;
    while (e < previous_.size() && previous_.a[e] == p.a && previous_.b[e] == p.b) ++e;
    return e;
  };
  std::size_t count = 0;
  for (std::size_t k = 0, j = 0; k < pairs.size(); ++k) {
    if (kept(k)) {
      const std::size_t e = previous_range(j, pairs[k]);
      count += e - j;
      j = e;
    } else if (hit_[k]) {
      count += manifolds_[k].points.size();
    }
  }
  current_.resize(count);
  normal_old_.resize(count);
  area_old_.resize(count);
  elastic_old_.resize(count);
  fresh_.assign(count, 0);
  keep_.assign(count, 0);
  pair_begin_.resize(pairs.size());
  pair_count_.resize(pairs.size());
  touched_.clear();
  // The springs of old pairs that left the pair list take their energy with them, booked first and in key
  // order as reindex_pairs() does, so that both paths book the same sum bit for bit (checkpoint restarts
  // take this path at their first detection, the uninterrupted run write_pairs()).
  for (std::size_t q = 0, k = 0; q < previous_.size(); ++q) {
    const contact::BodyPair old_pair{previous_.a[q], previous_.b[q]};
    while (k < pairs.size() && pairs[k] < old_pair) ++k;
    if (k == pairs.size() || !(pairs[k] == old_pair)) geometry_step_ -= previous_.elastic[q];
  }
  std::size_t s = 0, j = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pair_begin_[k] = s;
    pair_count_[k] = 0;
    if (kept(k)) {
      const std::size_t e = previous_range(j, pairs[k]);
      copy_slots(previous_, j, e - j, current_, s, true);  // with the outputs: see evaluate_laws, inert
      pair_count_[k] = static_cast<std::uint32_t>(e - j);
      std::copy(previous_.normal.begin() + static_cast<std::ptrdiff_t>(j),
                previous_.normal.begin() + static_cast<std::ptrdiff_t>(e),
                normal_old_.begin() + static_cast<std::ptrdiff_t>(s));
      std::fill(keep_.begin() + static_cast<std::ptrdiff_t>(s),
                keep_.begin() + static_cast<std::ptrdiff_t>(s + (e - j)), 1);
      s += e - j;
      j = e;
      continue;
    }
    if (!hit_[k]) {
      // A pair that separated: its springs take their energy with them (as write_pairs() books it).
      const std::size_t e = previous_range(j, pairs[k]);
      for (std::size_t q = j; q < e; ++q) geometry_step_ -= previous_.elastic[q];
      j = e;
      continue;
    }
    const contact::Manifold& m = manifolds_[k];
    // The previous sub-contacts of this pair (the merge cursor skips those of pairs that are gone).
    while (j < previous_.size() && (previous_.a[j] < m.a || (previous_.a[j] == m.a && previous_.b[j] < m.b))) ++j;
    std::size_t e = j;
    while (e < previous_.size() && previous_.a[e] == m.a && previous_.b[e] == m.b) ++e;
    const std::size_t first = s;
    s = write_detected(m,
                       Slots{previous_.feature.data() + j, previous_.normal.data() + j, previous_.history.data() + j,
                             previous_.area.data() + j, previous_.elastic.data() + j, e - j},
                       s);
    pair_count_[k] = static_cast<std::uint32_t>(s - first);
    touched_.push_back({first, s});
    j = e;
  }
  live_ = s;
  compact_ = true;
  split_ = false;
  split_pending_ = splits();
  reserve_storage(s);  // the old list in previous_ is no longer read
  index_chunks();
  indexed_pairs_ = pairs;
  pair_index_valid_ = true;
  layout_changed_ = true;
  pair_rule_valid_ = false;  // classify_pairs() once the law indices are rebuilt
  world.stage_times().add("contacts.list", sw.seconds());
}

void ContactModel::redetect_in_place(World& world) {
  const std::vector<contact::BodyPair>& pairs = broad_->pairs();
  const std::size_t r = redetect_pairs_.size();
  if (narrow_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    narrow_.resize(static_cast<std::size_t>(omp_get_max_threads()), contact::NarrowPhase(settings_.detection.narrow));
  {
    Stopwatch sw;
    manifolds_.resize(pairs.size());
    hit_.resize(pairs.size());
#pragma omp parallel for schedule(dynamic, 64) if (static_cast <std::ptrdiff_t>(r) >= kParallelMin)
    for (std::ptrdiff_t q = 0; q < static_cast<std::ptrdiff_t>(r); ++q) {
      const std::size_t k = redetect_pairs_[static_cast<std::size_t>(q)];
      const contact::BodyPair& p = pairs[k];
      contact::NarrowPhase& np = narrow_[static_cast<std::size_t>(omp_get_thread_num())];
      hit_[k] = np.detect(p.a, posed_[p.a], p.b, posed_[p.b], manifolds_[k]) ? 1 : 0;
    }
    world.stage_times().add("contacts.narrow_phase", sw.seconds());
  }
  write_pairs(world, redetect_pairs_);
}

void ContactModel::write_pairs(World& world, const std::vector<std::size_t>& detected) {
  const std::vector<contact::BodyPair>& pairs = broad_->pairs();
  Stopwatch sw;
  // The slots detected last time are kept now: a rebuild would give them keep 1, fresh 0 and their normal
  // as the previous one.
  for (const std::array<std::size_t, 2>& t : touched_)
    for (std::size_t s = t[0]; s < t[1]; ++s) {
      keep_[s] = 1;
      fresh_[s] = 0;
      normal_old_[s] = current_.normal[s];
    }
  touched_.clear();
  // Holes left by earlier re-detections, and the pairs moved to the end of the storage (which the law pass
  // reads out of order): compact once they are 1/32 of the list. Measured on RockMass 22^3 at d = 1 mm
  // (about 1,200 slots move per step): 1/4 45 % slower law pass, 1/8 and 1/16 10 %, 1/64 and 1/128 spend
  // more in the copies (docs/performance/engine.md, session 3).
  // With a geometry update distance (the incremental path) the compaction splits the layout (compact()), and
  // the first one after a detection that rebuilt the list in key order comes at once.
  if (split_pending_ || current_.size() > live_ + live_ / 32 + kChunk) {
    compact(splits());
    split_pending_ = false;
  }
  // A pair with no more sub-contacts than before is written over its range (leaving a hole at its end if
  // it has fewer); one with more moves to new slots at the end of the storage (its old range becomes a
  // hole). The list in key order is the pairs' ranges in pair order (sub_contacts(), export_state()).
  const auto new_count = [&](std::size_t k) { return hit_[k] ? manifolds_[k].points.size() : std::size_t{0}; };
  std::size_t grow = 0;
  for (std::size_t k : detected)
    if (new_count(k) > pair_count_[k]) grow += new_count(k);
  std::size_t tail = current_.size();
  if (grow > 0) {
    const std::size_t size = tail + grow;
    current_.resize(size);
    normal_old_.resize(size);
    area_old_.resize(size);
    elastic_old_.resize(size);
    law_of_.resize(size);
    effective_mass_.resize(size);
    fresh_.resize(size);
    keep_.resize(size);
  }
  for (std::size_t k : detected) {
    const std::size_t begin = pair_begin_[k], old = pair_count_[k], count = new_count(k);
    if (count > 0 && count == old && same_features(manifolds_[k], begin)) {
      // The same features as before (the common case): only the geometry changes, the histories stay.
      write_geometry(manifolds_[k], begin);
      touched_.push_back({begin, begin + count});
      continue;
    }
    // The pair's previous sub-contacts, copied aside for the merge (its slots may be overwritten).
    const auto at = [&](auto& v) { return v.begin() + static_cast<std::ptrdiff_t>(begin); };
    old_feature_.assign(at(current_.feature), at(current_.feature) + static_cast<std::ptrdiff_t>(old));
    old_normal_.assign(at(current_.normal), at(current_.normal) + static_cast<std::ptrdiff_t>(old));
    old_history_.assign(at(current_.history), at(current_.history) + static_cast<std::ptrdiff_t>(old));
    old_area_.assign(at(current_.area), at(current_.area) + static_cast<std::ptrdiff_t>(old));
    old_elastic_.assign(at(current_.elastic), at(current_.elastic) + static_cast<std::ptrdiff_t>(old));
    const std::size_t first = count > old ? tail : begin;
    if (count != old) compact_ = false;
    live_ = live_ - old + count;
    pair_begin_[k] = first;
    pair_count_[k] = static_cast<std::uint32_t>(count);
    if (count == 0) {
      for (double e : old_elastic_) geometry_step_ -= e;  // the pair separated
      continue;
    }
    const std::size_t last = write_detected(
        manifolds_[k],
        Slots{old_feature_.data(), old_normal_.data(), old_history_.data(), old_area_.data(), old_elastic_.data(), old},
        first);
    const double mass = pair_effective_mass(world, pairs[k].a, pairs[k].b);
    for (std::size_t s = first; s < last; ++s) {
      law_of_[s] = law_index(current_.a[s], current_.b[s], current_.feature[s]);
      effective_mass_[s] = mass;
    }
    if (count > old) tail = last;
    touched_.push_back({first, last});
  }
  if (pair_rule_valid_)
    for (std::size_t k : detected) classify_pair(world, k);
  index_chunks();
  world.stage_times().add("contacts.list", sw.seconds());
}

void ContactModel::reindex_pairs(const World& world) {
  const std::vector<contact::BodyPair>& pairs = broad_->pairs();
  // A pair the broad phase dropped leaves a hole; its springs take their energy with them.
  const auto drop_pair = [&](std::size_t j) {
    for (std::size_t s = pair_begin_[j]; s < pair_begin_[j] + pair_count_[j]; ++s)
      geometry_step_ -= current_.elastic[s];
    live_ -= pair_count_[j];
    compact_ = false;
  };
  std::vector<std::size_t> begin(pairs.size(), 0);
  std::vector<std::uint32_t> count(pairs.size(), 0);
  std::size_t j = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    for (; j < indexed_pairs_.size() && indexed_pairs_[j] < pairs[k]; ++j)
      if (pair_count_[j] > 0) drop_pair(j);
    if (j < indexed_pairs_.size() && indexed_pairs_[j] == pairs[k]) {
      begin[k] = pair_begin_[j];
      count[k] = pair_count_[j];
      ++j;
    }
  }
  for (; j < indexed_pairs_.size(); ++j)
    if (pair_count_[j] > 0) drop_pair(j);
  pair_begin_.swap(begin);
  pair_count_.swap(count);
  indexed_pairs_ = pairs;
  index_gather(world);
  classify_pairs(world);
}

void ContactModel::index_gather(const World& world) {
  // Per-body gather lists (CSR) of pair indices in pair order.
  const int n = world.body_count();
  const std::vector<contact::BodyPair>& pairs = broad_->pairs();
  body_begin_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const contact::BodyPair& p : pairs) {
    ++body_begin_[static_cast<std::size_t>(p.a) + 1];
    ++body_begin_[static_cast<std::size_t>(p.b) + 1];
  }
  for (int i = 0; i < n; ++i) body_begin_[static_cast<std::size_t>(i) + 1] += body_begin_[static_cast<std::size_t>(i)];
  body_pairs_.resize(2 * pairs.size());
  std::vector<int> fill(body_begin_.begin(), body_begin_.end() - 1);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    body_pairs_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pairs[k].a)]++)] = static_cast<int>(k);
    body_pairs_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pairs[k].b)]++)] = static_cast<int>(k);
  }
}

void ContactModel::index_sub_contacts(const World& world) {
  if (!pair_index_valid_ && !build_pair_index())
    throw NumericalError("contact model: a sub-contact is not a candidate pair of the broad phase");
  const std::vector<contact::BodyPair>& pairs = broad_->pairs();
  law_of_.resize(current_.size());
  effective_mass_.resize(current_.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const double mass = pair_effective_mass(world, pairs[k].a, pairs[k].b);
    for (std::size_t s = pair_begin_[k]; s < pair_begin_[k] + pair_count_[k]; ++s) {
      law_of_[s] = law_index(current_.a[s], current_.b[s], current_.feature[s]);
      effective_mass_[s] = mass;
    }
  }
  index_gather(world);
  classify_pairs(world);
  layout_changed_ = false;
}

std::uint8_t ContactModel::pair_rule(const World& world, std::size_t k) const {
  if (kept_by_approach(world, k, true)) return kPairApproach;
  const std::size_t begin = pair_begin_[k], end = begin + pair_count_[k];
  if (begin == end) return kPairGeneral;
  for (std::size_t s = begin; s < end; ++s) {
    const std::size_t law = static_cast<std::size_t>(law_of_[s]);
    if (is_inert(current_.area[s], law_uses_area_[law]) || !coulomb_table_.is_coulomb[law]) return kPairGeneral;
  }
  return kPairCoulomb;
}

void ContactModel::classify_pairs(const World& world) {
  pair_rule_.resize(pair_count_.size());
  for (std::size_t k = 0; k < pair_count_.size(); ++k) pair_rule_[k] = pair_rule(world, k);
  pair_rule_valid_ = true;
  approach_valid_ = false;
  pair_active_.resize(pair_count_.size());
  for (std::size_t k = 0; k < pair_count_.size(); ++k) pair_active_[k] = gather_active(k) ? 1 : 0;
  active_pairs_.resize(body_pairs_.size());
  body_active_.resize(static_cast<std::size_t>(world.body_count()));
  for (BodyId i = 0; i < world.body_count(); ++i) list_active(i);
}

void ContactModel::classify_pair(const World& world, std::size_t k) {
  pair_rule_[k] = pair_rule(world, k);
  approach_valid_ = false;
  const std::uint8_t active = gather_active(k) ? 1 : 0;
  if (active == pair_active_[k]) return;
  pair_active_[k] = active;
  const contact::BodyPair& p = broad_->pairs()[k];
  list_active(p.a);
  list_active(p.b);
}

bool ContactModel::gather_active(std::size_t k) const {
  if (pair_rule_[k] == kPairApproach || pair_count_[k] == 0) return false;
  if (pair_rule_[k] == kPairCoulomb) return true;  // a kPairCoulomb pair has an area
  // A pair whose sub-contacts are all inert (area 0: a degenerate polygon of coplanar faces, see
  // evaluate_laws) has force 0 at every point: its points and forces are not read.
  for (std::size_t s = pair_begin_[k]; s < pair_begin_[k] + pair_count_[k]; ++s)
    if (!is_inert(current_.area[s], law_uses_area_[static_cast<std::size_t>(law_of_[s])])) return true;
  return false;
}

void ContactModel::list_active(BodyId i) {
  const std::vector<contact::BodyPair>& pairs = broad_->pairs();
  const std::size_t u = static_cast<std::size_t>(i);
  int n = 0;
  for (int q = body_begin_[u]; q < body_begin_[u + 1]; ++q) {
    const std::size_t k = static_cast<std::size_t>(body_pairs_[static_cast<std::size_t>(q)]);
    if (pair_active_[k] != 0)
      active_pairs_[static_cast<std::size_t>(body_begin_[u] + n++)] =
          2 * static_cast<int>(k) + (pairs[k].b == i ? 1 : 0);
  }
  body_active_[u] = n;
}

void ContactModel::evaluate_laws(const World& world, double dt, bool advance_all) {
  const std::size_t m = live_;
  const double zeta = settings_.contact_damping;
  const double h = last_dt_;
  const bool initial_stress = first_evaluation_ && settings_.initial_stress.has_value();
  const std::size_t chunks = (m + kChunk - 1) / kChunk;
  chunk_sums_.resize(chunks);
  // Arrays of the loop, hoisted so that the compiler sees plain pointers.
  const BodyId* A = current_.a.data();
  const BodyId* B = current_.b.data();
  Vec3* point = current_.point.data();
  const Vec3* normal = current_.normal.data();
  const double* area = current_.area.data();
  double* overlap = current_.overlap.data();
  joints::ContactHistory* history = current_.history.data();
  const std::size_t storage = current_.history.size();  // slots, holes included
  Vec3* force = current_.force.data();
  double* normal_force = current_.normal_force.data();
  double* elastic = current_.elastic.data();
  std::uint8_t* events = current_.events.data();
  double* drift = current_.drift.data();
  const double* margin = current_.normal_margin.data();
  const double tolerance_factor = settings_.normal_margin_tolerance;
  // The re-detection test of every sub-contact, evaluated here on the drift just advanced and read by the next
  // compute() (nothing changes the drift, margin or overlap in between).
  if (exceeded_.size() < storage) exceeded_.resize(storage);
  std::uint8_t* exceeded = exceeded_.data();
  const std::uint8_t* keep = keep_.data();
  const std::uint8_t* fresh_flag = fresh_.data();
  const Vec3* normal_old = normal_old_.data();
  // Slots index the storage (holes included), not the list: every detection sizes these to it; a model
  // restored from a checkpoint has them empty until its first detection.
  if (area_old_.size() < storage) area_old_.resize(storage, 0.0), elastic_old_.resize(storage, 0.0);
  const double* area_old = area_old_.data();
  const double* elastic_old = elastic_old_.data();
  // The first law pass sets the initial elastic energy (World's ledger); later ones book what a detection
  // changed (geometry_energy()).
  const bool book_geometry = !first_evaluation_;
  const int* law_of = law_of_.data();
  const double* effective_mass = effective_mass_.data();
  const joints::JointLaw* laws = laws_.data();
  const std::size_t* pair_begin = pair_begin_.data();
  const std::uint32_t* pair_count = pair_count_.data();
  const std::size_t pair_total = pair_count_.size();
  const std::array<std::size_t, 2>* chunk_start = chunk_start_.data();
  // One pass over the sub-contacts; energies are summed per fixed chunk in sub-contact order (thread-count
  // independent). The vector kernel steps kept LinearCoulomb sub-contacts eight or four at a time, bitwise as the scalar path
  // (engine/coulomb_kernel.hpp); it has no dashpot and no in-situ stress.
  int width = 0;
  const detail::KeptCoulombKernel step_lanes = settings_.simd && zeta == 0.0 && !initial_stress
      ? detail::kept_coulomb_kernel(settings_.simd_lanes, width)
      : nullptr;
  const bool vector_kernel = step_lanes != nullptr;
  // The run form (4 lanes, AVX2) steps each whole face-face pair, also beside the 8-lane kernel unless 8 lanes
  // were asked for: its contiguous loads and in-register resultant beat the 8-lane kernel's gathers (docs/
  // performance/engine.md, "Session 14"). Bitwise alike: each width is bitwise the scalar path.
  int run_width = 0;
  const bool run_form =
      vector_kernel && settings_.simd_lanes != 8 && detail::kept_coulomb_kernel(4, run_width) != nullptr;
  detail::KeptCoulombArgs kernel{};
  if (vector_kernel && m > 0)
    kernel = {A,
              B,
              world.position(0).data(),
              world.velocity(0).data(),
              world.angular_velocity(0).data(),
              world.radius_data(),
              point->data(),
              normal->data(),
              area,
              overlap,
              drift,
              reinterpret_cast<double*>(history),
              force->data(),
              normal_force,
              elastic,
              events,
              law_of,
              detail::view(coulomb_table_),
              h,
              margin,
              exceeded,
              tolerance_factor};
  const std::uint8_t* is_coulomb = coulomb_table_.is_coulomb.data();
  if (!pair_rule_valid_ || pair_rule_.size() != pair_total) classify_pairs(world);
  // A record of an earlier pass (or of another pair, after a new pair list) never has this pass's stamp.
  const double stamp = ++resultant_stamp_;
  if (pair_resultant_.size() < detail::kResultantDoubles * (storage / 4 + 1))
    pair_resultant_.resize(detail::kResultantDoubles * (storage / 4 + 1), std::numeric_limits<double>::quiet_NaN());
  double* resultant = pair_resultant_.data();
  const std::uint8_t* rule = pair_rule_.data();
  if (!approach_valid_) {
    approach_.clear();
    for (std::size_t k = 0; k < pair_total; ++k) {
      if (rule[k] != kPairApproach || pair_count[k] == 0) continue;
      const std::size_t first = pair_begin[k];
      const Vec3& nk = normal[first];
      approach_.push_back({{nk.x(), nk.y(), nk.z()},
                           tolerance_factor * (world.radius(A[first]) + world.radius(B[first])),
                           first,
                           pair_count[k],
                           A[first],
                           B[first]});
    }
    approach_valid_ = true;
  }
  // |w| r of every block [m/s] (the approach rule's bound of a support point's turn), once per block.
  spin_reach_.resize(static_cast<std::size_t>(world.body_count()));
  for (BodyId i = 0; i < world.body_count(); ++i)
    spin_reach_[static_cast<std::size_t>(i)] = world.angular_velocity(i).norm() * world.radius(i);
  const double* spin_reach = spin_reach_.data();
  std::uint64_t vector_lanes = 0;
#pragma omp parallel for schedule(static) reduction(+ : vector_lanes) if (chunks > 1 && static_cast<std::ptrdiff_t>(m) >= kParallelMin)
  for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(chunks); ++c) {
    // Per position in the chunk (sub-contact order): the energies, summed in that order at the end.
    std::array<double, kChunk> elastic_at, slip_at, viscous_at, geometry_at;
    // One sub-contact by the scalar path: rigid-motion update of the kept geometry (overlap change =
    // relative normal velocity x the last step, point moved with the mean motion, at the point before the
    // move), then the law at the moved point.
    const auto scalar = [&](std::size_t s, std::size_t q) {
      const BodyId a = A[s], b = B[s];
      const Vec3 xa = world.position(a), xb = world.position(b);
      const Vec3 ua = world.velocity(a), ub = world.velocity(b);
      const Vec3 wa = world.angular_velocity(a), wb = world.angular_velocity(b);
      const double radii = world.radius(a) + world.radius(b);
      // Relative velocity of any point x of either block in the frame of the other: v_rel(p) +
      // (w_b - w_a) x (x - p), with |x - p| <= 2 (r_a + r_b).
      const double spin_drift = (wb - wa).norm() * 2.0 * radii;
      const Vec3 n = normal[s];
      // A sub-contact that follows the rigid motion has no new normal and is not new.
      const bool advanced = advance_all || keep[s] != 0;
      const bool fresh = !advanced && fresh_flag[s] != 0;
      Vec3 p = point[s];
      if (advanced) {
        const Vec3 va = ua + wa.cross(p - xa), vb = ub + wb.cross(p - xb);
        overlap[s] -= (vb - va).dot(n) * h;
        drift[s] += ((vb - va).norm() + spin_drift) * h;
        p += 0.5 * (va + vb) * h;
        point[s] = p;
      }
      exceeded[s] = margin_exceeded(drift[s], margin[s], tolerance_factor * radii) ? 1 : 0;
      const Vec3 v_rel = Vec3(ub + wb.cross(p - xb)) - Vec3(ua + wa.cross(p - xa));
      joints::ContactKinematics k;
      k.normal = n;
      k.normal_old = advanced ? n : normal_old[s];
      k.twist = fresh ? 0.0 : 0.5 * h * n.dot(wa + wb);
      k.overlap = overlap[s];
      k.shear_increment = fresh ? Vec3::Zero() : Vec3(v_rel * h);
      k.area = area[s];
      k.dt = dt;
      k.closing_velocity = -v_rel.dot(n);
      k.effective_mass = effective_mass[s];
      const joints::JointLaw& law = laws[law_of[s]];
      // A sub-contact first detected across a gap (interaction range > 0) was never in contact: it is not
      // bonded (no peak tensile strength or cohesion, no intact bridge) and carries no in-situ stress.
      const bool gap = (fresh || initial_stress) && born_across_gap(k.overlap, radii);
      if (fresh && gap) history[s].state |= kNeverBonded;
      if (initial_stress && !gap) {
        const joints::JointStress js = joints::joint_stress_from_tensor(*settings_.initial_stress, n);
        joints::set_initial_stress(law, k, js.sigma_n, js.tau, history[s]);
      }
      const joints::ContactResult r = joints::evaluate(law, k, history[s]);
      Vec3 f = r.normal_force * n + r.shear_force;
      double dissipated = r.damping_dissipation;
      if (zeta > 0.0 && r.normal_force > 0.0) {
        const joints::ContactStiffness kt = joints::stiffness(law, k, history[s]);  // [N/m]
        const double cn = 2.0 * zeta * std::sqrt(kt.normal * k.effective_mass);
        const double cs = 2.0 * zeta * std::sqrt(kt.shear * k.effective_mass);
        // No shear dashpot on a slipping contact: its shear force is the Coulomb limit, and a dashpot
        // would add a rate-dependent resistance to sliding. Nor on a new one: its first step has no shear
        // increment, so the law cannot tell whether it slips, and a dashpot on the whole tangential velocity
        // brakes a block that lands sliding in one step (a frictionless cube spinning at 0.05 rad/s on a
        // pedestal turned 0.435 rad instead of 0.8 in 16 s, and the dashpot's dissipation estimate c v^2 dt,
        // wrong for a force that large, broke the energy balance: test_verification.cpp, EnergyLedger).
        const bool shear_dashpot = !fresh && !(r.events & joints::kSlipping);
        const Vec3 vt = shear_dashpot ? Vec3(v_rel - n * v_rel.dot(n)) : Vec3::Zero();
        const Vec3 fd = cn * k.closing_velocity * n - cs * vt;
        f += fd;
        dissipated += (cn * k.closing_velocity * k.closing_velocity + cs * vt.squaredNorm()) * dt;
      }
      force[s] = f;
      normal_force[s] = r.normal_force;
      elastic[s] = r.elastic_energy;
      events[s] = r.events;
      elastic_at[q] = r.elastic_energy;
      slip_at[q] = r.slip_dissipation;
      viscous_at[q] = dissipated;
      // A detected sub-contact's springs hold the stresses of the law on the new area: the change of area
      // (all of it for a new sub-contact) changed their energy without work. The sphere laws' stiffness
      // does not depend on the area.
      double geometry = 0.0;
      if (!advanced && book_geometry) {
        const double a_old = area_old[s];
        if (a_old == 0.0) geometry = r.elastic_energy;
        else if (law_uses_area_[static_cast<std::size_t>(law_of[s])])
          // energy per area at the mean of the old and the new state (trapezoid rule: second order in dt;
          // a sub-contact of area 0 is inert, above)
          geometry = (k.area - a_old) * 0.5 * (r.elastic_energy / k.area + elastic_old[s] / a_old);
      }
      geometry_at[q] = geometry;
    };
    // A sub-contact without area (a polygon of coplanar faces that degenerated to a segment or a point,
    // docs/joints.md) carries nothing whatever its overlap: no law, force 0, its history kept as it is, its
    // geometry as detected until the pair is re-detected. Only its drift advances, so that the margin rule
    // re-detects the pair once it could have an area again; the bound is any point's, so one value per pair
    // (`pair_drift`, computed at its first such sub-contact of the chunk) serves all of them.
    const auto inert = [&](std::size_t s, std::size_t q, double& pair_drift, bool by_approach) {
      const bool advanced = advance_all || keep[s] != 0;
      const BodyId a = A[s], b = B[s];
      const double tolerance = tolerance_factor * (world.radius(a) + world.radius(b));
      if (advanced) {
        if (std::isnan(pair_drift)) {
          const Vec3 xa = world.position(a), xb = world.position(b);
          const Vec3 wa = world.angular_velocity(a), wb = world.angular_velocity(b);
          const Vec3 va = world.velocity(a) + wa.cross(point[s] - xa), vb = world.velocity(b) + wb.cross(point[s] - xb);
          pair_drift = ((vb - va).norm() + (wb - wa).norm() * 2.0 * (world.radius(a) + world.radius(b))) * h;
        }
        drift[s] += pair_drift;
      } else {
        if (fresh_flag[s] != 0 && born_across_gap(overlap[s], world.radius(a) + world.radius(b)))
          history[s].state |= kNeverBonded;
        // Written once, at the evaluation after the detection; kept, the slot holds these zeros (the merge and
        // the compaction copy them, a checkpoint restores them).
        force[s] = Vec3::Zero();
        normal_force[s] = 0.0;
        elastic[s] = 0.0;
        events[s] = 0;
      }
      exceeded[s] = (by_approach ? approach_exceeded(overlap[s], drift[s], tolerance)
                                 : margin_exceeded(drift[s], margin[s], tolerance))
          ? 1
          : 0;
      elastic_at[q] = slip_at[q] = viscous_at[q] = 0.0;
      geometry_at[q] = !advanced && book_geometry && area_old[s] != 0.0 ? -elastic_old[s] : 0.0;
    };
    const std::uint8_t* uses_area = law_uses_area_.data();
    // The history record kHistoryAhead slots on; of a sub-contact that slipped in the last step (and will
    // likely slip again) also its second cache line, where a slip adds to the plastic shear.
    const auto prefetch_history = [&](std::size_t s) {
      if (s + kHistoryAhead >= storage) return;
      __builtin_prefetch(history + s + kHistoryAhead, 1);
      if (events[s + kHistoryAhead] & joints::kSlipping)
        __builtin_prefetch(&history[s + kHistoryAhead].plastic_shear, 1);
    };
    // The energies of `count` sub-contacts the kernel stepped (`done`: its mask); the others by the scalar path.
    const auto finish = [&](const std::size_t* slots, const std::size_t* at, int count, unsigned done,
                            const double* slip) {
      vector_lanes += static_cast<std::uint64_t>(__builtin_popcount(done));
      for (int l = 0; l < count; ++l) {
        if (done >> l & 1u) {
          elastic_at[at[l]] = elastic[slots[l]];
          slip_at[at[l]] = slip[l];
          viscous_at[at[l]] = 0.0;
          geometry_at[at[l]] = 0.0;
        } else {
          scalar(slots[l], at[l]);
        }
      }
    };
    // Steps `count` sub-contacts by the kernel, those it leaves by the scalar path.
    const auto run_batch = [&](const std::size_t* slots, const std::size_t* at, int count) {
      double slip[8];
      finish(slots, at, count, step_lanes(kernel, slots, count, slip), slip);
    };
    // The pending batch, filled across pairs.
    std::size_t lane_slot[8], lane_at[8];
    int lanes = 0;
    const auto run_lanes = [&]() {
      if (lanes > 0) run_batch(lane_slot, lane_at, lanes);
      lanes = 0;
    };
    // The chunk's sub-contacts in key order: pair ranges from (pair, offset) chunk_start[c] on.
    std::size_t left = std::min(m, (static_cast<std::size_t>(c) + 1) * kChunk) - static_cast<std::size_t>(c) * kChunk;
    std::size_t pair = chunk_start[c][0], offset = chunk_start[c][1], q = 0;
    for (; left > 0; ++pair, offset = 0) {
      if (pair >= pair_total) break;
      const std::size_t range_end = pair_begin[pair] + pair_count[pair];
      double pair_drift = std::numeric_limits<double>::quiet_NaN();  // computed at its first inert sub-contact
      const std::size_t first = pair_begin[pair];
      if (rule[pair] == kPairCoulomb && vector_kernel && (advance_all || keep[first] != 0)) {
        // Kept and all LinearCoulomb with an area: every sub-contact goes to the vector kernel.
        const std::size_t end = std::min(range_end, first + offset + left);
        if (end - (first + offset) == 4 && run_form) {
          // Four slots of one pair (a face-face pair): a batch of the run form, which reads them without
          // gathers (the pending batch waits; the lanes are independent). If these are all the
          // pair's slots (not the end of a pair split between chunks), the kernel also sums its resultant.
          // Read as streams, its slots need no software prefetch (with the split layout it measured no better).
          std::size_t slots[4], at[4];
          for (int l = 0; l < 4; ++l)
            slots[l] = first + offset + static_cast<std::size_t>(l), at[l] = q + static_cast<std::size_t>(l);
          double slip[4];
          double* pair_sum =
              offset == 0 && pair_count[pair] == 4 ? resultant + detail::kResultantDoubles * (first / 4) : nullptr;
          finish(slots, at, 4, detail::kept_coulomb_run_avx2(kernel, first + offset, slip, pair_sum, stamp), slip);
          q += 4;
          left -= 4;
          continue;
        }
        for (std::size_t s = first + offset; s < end; ++s, ++q) {
          prefetch_history(s);
          lane_slot[lanes] = s, lane_at[lanes] = q;
          if (++lanes == width) run_lanes();
        }
        left -= end - (first + offset);
        continue;
      }
      if (rule[pair] == kPairApproach && (advance_all || keep[first] != 0)) {
        // Kept under the approach rule: stepped by the loop over approach_ below. Its energies are +0, which
        // the chunk sums may skip without changing a bit (a sum from +0 never becomes -0).
        left -= std::min(range_end, first + offset + left) - (first + offset);
        continue;
      }
      for (std::size_t s = pair_begin[pair] + offset; s < range_end && left > 0; ++s, --left, ++q) {
        if (is_inert(area[s], uses_area[law_of[s]])) {
          inert(s, q, pair_drift, rule[pair] == kPairApproach);
        } else if (vector_kernel && (advance_all || keep[s] != 0) && is_coulomb[law_of[s]]) {
          prefetch_history(s);
          lane_slot[lanes] = s, lane_at[lanes] = q;
          if (++lanes == width) run_lanes();
        } else {
          scalar(s, q);
        }
      }
    }
    run_lanes();  // fewer than a full batch left
    double elastic_sum = 0.0, slip_sum = 0.0, viscous_sum = 0.0, geometry_sum = 0.0;
    for (std::size_t i = 0; i < q; ++i) {
      elastic_sum += elastic_at[i];
      slip_sum += slip_at[i];
      viscous_sum += viscous_at[i];
      geometry_sum += geometry_at[i];
    }
    chunk_sums_[static_cast<std::size_t>(c)] = {elastic_sum, slip_sum, viscous_sum, geometry_sum};
  }
  // The kept pairs of the approach rule (compute()): inert, so only their drift advances, a bound of how much
  // deeper they get along their normal n from the motion of the centroids and the turn of each block about its
  // own: (n.(v_a - v_b) + |w_a| r_a + |w_b| r_b) h. A loop of their own over their compact records: their
  // slots are stored after the others (compact()), and the loop reads nothing else of them.
  const ApproachPair* approach = approach_.data();
  const std::ptrdiff_t approach_count = static_cast<std::ptrdiff_t>(approach_.size());
#pragma omp parallel for schedule(static) if (approach_count >= kParallelMin)
  for (std::ptrdiff_t j = 0; j < approach_count; ++j) {
    const ApproachPair& p = approach[j];
    if (!advance_all && keep[p.first] == 0) continue;  // detected this step: stepped by the chunk loop
    const Vec3 n(p.normal[0], p.normal[1], p.normal[2]);
    const double pair_drift =
        (n.dot(world.velocity(p.a) - world.velocity(p.b)) + spin_reach[p.a] + spin_reach[p.b]) * h;
    for (std::size_t s = p.first; s < p.first + p.count; ++s) {
      drift[s] += pair_drift;
      exceeded[s] = approach_exceeded(overlap[s], drift[s], p.tolerance) ? 1 : 0;
    }
  }
  vector_lanes_ += vector_lanes;
  exceeded_valid_ = true;
  first_evaluation_ = false;
  double elastic_total = 0.0, slip_total = 0.0, viscous_total = 0.0;
  double geometry_total = geometry_step_;
  for (const std::array<double, 4>& cs : chunk_sums_) {
    elastic_total += cs[0];
    slip_total += cs[1];
    viscous_total += cs[2];
    geometry_total += cs[3];
  }
  elastic_ = elastic_total;
  friction_ += slip_total;
  viscous_ += viscous_total;
  if (book_geometry) geometry_ += geometry_total;
  geometry_step_ = 0.0;
}

void ContactModel::gather(World& world) {
  const int n = world.body_count();
  const Vec3* point = current_.point.data();
  const Vec3* force = current_.force.data();
  const int* begin = body_begin_.data();
  const int* active = active_pairs_.data();
  const int* active_count = body_active_.data();
  const std::size_t* pair_begin = pair_begin_.data();
  const std::uint32_t* pair_count = pair_count_.data();
  const double* resultant = pair_resultant_.data();
  const double stamp = resultant_stamp_;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (BodyId i = 0; i < n; ++i) {
    const Vec3 x = world.position(i);
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    double magnitude = 0.0;
    for (int q = begin[i]; q < begin[i] + active_count[i]; ++q) {
      const std::size_t k = static_cast<std::size_t>(active[q] >> 1);
      const bool side_b = (active[q] & 1) != 0;
      // The pair's resultant: the force sum, the torque sum about this block's centroid of each force at its
      // point, and the sum of the magnitudes, each over the pair's slots in slot order from the first slot's
      // term. The law kernel wrote it for the pairs it stepped as a run (stamped with this pass), with the same
      // operations in the same order (engine/coulomb_kernel_lanes.hpp); the other pairs are summed here.
      Vec3 fk, tk;
      double mk;
      const double* r = resultant + detail::kResultantDoubles * (pair_begin[k] / 4);
      if (pair_count[k] == 4 && r[detail::kResultantStamp] == stamp) {
        const double* torque = r + (side_b ? detail::kResultantTorqueB : detail::kResultantTorqueA);
        fk = Vec3(r[0], r[1], r[2]);
        mk = r[detail::kResultantMagnitude];
        tk = Vec3(torque[0], torque[1], torque[2]);
      } else {
        const std::size_t first = pair_begin[k], end = first + pair_count[k];
        // Eigen's cross and norm do the kernel's operations in its order (engine/lanes_vec3.hpp).
        fk = force[first];
        tk = (point[first] - x).cross(force[first]);
        mk = force[first].norm();
        for (std::size_t s = first + 1; s < end; ++s) {
          fk += force[s];
          tk += (point[s] - x).cross(force[s]);
          mk += force[s].norm();
        }
      }
      // b receives +F, a receives -F. The sign is a factor, not a branch; x * -1 is -x exactly, so f + (-1 F) is
      // f - F bit for bit.
      const double sign = side_b ? 1.0 : -1.0;
      f += sign * fk;
      t += sign * tk;
      magnitude += mk;
    }
    world.add_contact_resultant(i, f, t, magnitude);
  }
}

void ContactModel::replace_laws(const joints::JointSettings& joint,
                                const std::vector<joints::JointSettings>& fracture_joint) {
  if (fracture_joint.size() != settings_.fracture_joint.size())
    throw InputError("replace_laws: " + std::to_string(fracture_joint.size()) + " fracture laws for a model of " +
                     std::to_string(settings_.fracture_joint.size()));
  std::vector<joints::JointLaw> laws{joints::make_joint_law(joint)};
  for (const joints::JointSettings& j : fracture_joint) {
    laws.push_back(joints::make_joint_law(j));
    laws.push_back(joints::make_bridge_law(j));
  }
  joints::ContactKinematics unit;
  unit.area = 1.0;
  for (std::size_t k = 0; k < laws.size(); ++k) {
    const joints::ContactStiffness a = joints::stiffness(laws[k], unit, joints::ContactHistory{});
    const joints::ContactStiffness b = joints::stiffness(laws_[k], unit, joints::ContactHistory{});
    if (laws[k].index() != laws_[k].index() || a.normal != b.normal || a.shear != b.shear ||
        (joints::uses_area(laws[k]) && tension_free(laws[k])) != (law_tension_free_[k] != 0))
      throw InputError("replace_laws: law " + std::to_string(k) + " differs in kind, stiffness or tension");
  }
  law_ = laws[0];
  laws_ = std::move(laws);
  coulomb_table_ = detail::CoulombTable(laws_);
  settings_.joint = joint;
  settings_.fracture_joint = fracture_joint;
}

ContactModel* install_contacts(World& world, const ContactModelSettings& settings) {
  auto model = std::make_unique<ContactModel>(world, settings);
  ContactModel* raw = model.get();
  world.set_interactions(std::move(model));
  return raw;
}

ContactModelState ContactModel::export_state() const {
  ContactModelState s;
  s.current = sub_contacts();
  if (compact_) {
    s.normal_old.assign(normal_old_.begin(), normal_old_.end());
    s.fresh.assign(fresh_.begin(), fresh_.end());
    s.keep.assign(keep_.begin(), keep_.end());
  } else {
    for (std::size_t k = 0; k < pair_count_.size(); ++k)
      for (std::size_t t = pair_begin_[k]; t < pair_begin_[k] + pair_count_[k]; ++t) {
        s.normal_old.push_back(normal_old_[t]);
        s.fresh.push_back(fresh_[t]);
        s.keep.push_back(keep_[t]);
      }
  }
  s.detected_position = detected_position_;
  s.detected_orientation = detected_orientation_;
  s.broad_phase_bounds = rebuild_bounds_;
  s.broad_phase_rebuilds = broad_phase_rebuilds();
  s.counters = counters();
  s.need_detection = need_detection_;
  s.first_evaluation = first_evaluation_;
  s.detections = detections_;
  s.last_dt = last_dt_;
  s.elastic = elastic_;
  s.friction = friction_;
  s.geometry = geometry_;
  s.viscous = viscous_;
  return s;
}

void ContactModel::import_state(const ContactModelState& s) {
  const std::size_t n = local_.size(), m = s.current.size();
  const auto check = [](std::size_t size, std::size_t expected, const char* what) {
    if (size != expected)
      throw InputError(std::string("contact state array '") + what + "' has " + std::to_string(size) +
                       " entries, expected " + std::to_string(expected));
  };
  const SubContactArrays& c = s.current;
  for (std::size_t size : {c.b.size(), c.feature.size(), c.type.size(), c.point.size(), c.normal.size(), c.area.size(),
                           c.overlap.size(), c.history.size(), c.force.size(), c.normal_force.size(), c.elastic.size(),
                           c.events.size(), c.normal_margin.size(), c.drift.size()})
    check(size, m, "sub_contacts");
  check(s.normal_old.size(), m, "normal_old");
  check(s.fresh.size(), m, "fresh");
  check(s.keep.size(), m, "keep");
  check(s.detected_position.size(), n, "detected_position");
  check(s.detected_orientation.size(), n, "detected_orientation");
  if (!s.broad_phase_bounds.empty()) check(s.broad_phase_bounds.size(), n, "broad_phase_bounds");
  for (std::size_t k = 0; k < m; ++k)
    if (c.a[k] < 0 || c.b[k] <= c.a[k] || static_cast<std::size_t>(c.b[k]) >= n)
      throw InputError("contact state: sub-contact " + std::to_string(k) + " names blocks " + std::to_string(c.a[k]) +
                       " and " + std::to_string(c.b[k]) + " of " + std::to_string(n));
  current_ = c;
  normal_old_.assign(s.normal_old.begin(), s.normal_old.end());
  fresh_.assign(s.fresh.begin(), s.fresh.end());
  keep_.assign(s.keep.begin(), s.keep.end());
  detected_position_ = s.detected_position;
  detected_orientation_ = s.detected_orientation;
  // The broad phase keeps Verlet boxes from its last rebuild: rebuilding it from the same bounds restores
  // the same boxes and pairs.
  broad_->invalidate();
  rebuild_bounds_ = s.broad_phase_bounds;
  if (!rebuild_bounds_.empty()) broad_->update(rebuild_bounds_);
  rebuilds_offset_ = static_cast<std::int64_t>(s.broad_phase_rebuilds) - static_cast<std::int64_t>(broad_->rebuilds());
  for (contact::NarrowPhase& np : narrow_) np.reset_counters();
  counters_offset_ = s.counters;
  need_detection_ = s.need_detection;
  first_evaluation_ = s.first_evaluation;
  detections_ = s.detections;
  last_dt_ = s.last_dt;
  elastic_ = s.elastic;
  friction_ = s.friction;
  geometry_ = s.geometry;
  viscous_ = s.viscous;
  layout_changed_ = true;  // law indices, reduced masses and gather lists are rebuilt for the new list
  split_ = false;
  approach_valid_ = false;
  pair_rule_valid_ = false;
  exceeded_valid_ = false;  // the re-detection tests are evaluated on the restored list
  if (!build_pair_index())
    throw InputError(
        "contact state: the sub-contacts are not sorted by (block a, block b) or name a pair of blocks "
        "that is not a candidate pair of the restored broad phase");
}

}  // namespace talus::engine
