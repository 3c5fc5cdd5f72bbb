#include "engine/contacts.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "core/error.hpp"

namespace talus::engine {

namespace {

/// The settings validated, with the interaction ranges raised to what the geometry update and the laws' tension
/// need (a contact lost by detection earlier would drop its tension without failing).
ContactModelSettings checked(const World& world, const ContactModelSettings& settings) {
  if (!(settings.contact_damping >= 0.0 && settings.contact_damping <= 1.0))
    throw InputError("contact damping must be in [0, 1], got " + std::to_string(settings.contact_damping));
  if (!(settings.geometry_update_distance >= 0.0) || !std::isfinite(settings.geometry_update_distance))
    throw InputError("geometry update distance must be finite and >= 0");
  if (!(settings.normal_margin_tolerance >= 0.0 && settings.normal_margin_tolerance <= 1e-2))
    throw InputError("normal margin tolerance must be in [0, 1e-2]");
  ContactModelSettings s = settings;
  const double range = std::max({settings.detection.narrow.interaction_range, 2.0 * settings.geometry_update_distance,
                                 ContactLaws::tension_range(world, settings)});
  s.detection.narrow.interaction_range = range;
  // The re-detection rule of a kept pair needs the margin of its normal (DetectionSchedule).
  s.detection.narrow.track_normal_margin = settings.geometry_update_distance > 0.0;
  s.detection.broad.interaction_range = std::max(settings.detection.broad.interaction_range, range);
  return s;
}

}  // namespace

ContactModel::ContactModel(const World& world, const ContactModelSettings& settings)
    : laws_(world, settings),
      settings_(checked(world, settings)),
      bodies_(world.body_count()),
      detector_(world, settings_.detection),
      store_(world, settings_.joint.point_contact_area_fraction,
             settings_.split_layout && settings_.geometry_update_distance > 0.0),
      schedule_(world.body_count(), settings_.geometry_update_distance, settings_.normal_margin_tolerance),
      law_pass_(settings_.contact_damping, settings_.initial_stress, settings_.normal_margin_tolerance) {}

std::size_t ContactModel::slipping_count() const {
  const HugePageVector<std::uint8_t>& events = sub_contacts().events;
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [](std::uint8_t e) { return (e & joints::kSlipping) != 0; }));
}

std::vector<joints::JointOpening> ContactModel::openings() const {
  const SubContactArrays& c = sub_contacts();
  std::vector<joints::JointOpening> out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const joints::JointLaw& law = laws_.laws()[static_cast<std::size_t>(laws_.law_of(c.a[i], c.b[i], c.feature[i]))];
    out[i] = joints::opening(law, c.overlap[i], c.history[i]);
  }
  return out;
}

void ContactModel::ensure_pair_index() {
  if (!store_.pair_index_valid() && !store_.build_pair_index(detector_.pairs()))
    throw NumericalError("contact model: a sub-contact is not a candidate pair of the broad phase");
}

void ContactModel::compute(World& world, double dt) {
  if (world.body_count() != bodies_) throw NumericalError("contact model built for a different number of blocks");
  store_.invalidate_view();
  detector_.set_simd_lanes(world.simd_lanes());
  // Which blocks have moved (or turned) by more than the update distance since their last detection, and which
  // kept pairs' normals could have changed since their detection (drift beyond half the normal margin)?
  bool any = schedule_.flag_moved(world);
  if (!schedule_.detection_due() && settings_.geometry_update_distance > 0.0) {
    ensure_pair_index();
    schedule_.flag_pairs(world, store_, laws_, detector_.pairs());
  }
  if (any) {
    detect(world, true);
    schedule_.detected();
  } else if (!schedule_.flagged().empty()) {
    // No block has moved beyond d: the pair list still holds (interaction range 2 d); only the flagged pairs are
    // posed and re-detected.
    any = true;
    detect(world, false);
    schedule_.detected();
  }
  if (store_.layout_changed()) {
    Stopwatch sw;
    index_sub_contacts(world);
    world.stage_times().add("contacts.gather", sw.seconds());
  }
  {
    Stopwatch sw;
    if (!store_.rules_valid()) classify_pairs(world);
    // Without a detection every sub-contact follows the rigid motion; after one, only the kept ones.
    law_pass_.run(world, store_, laws_, dt, !any);
    world.stage_times().add("contacts.joint_forces", sw.seconds());
  }
  {
    Stopwatch sw;
    gather_.gather(world, store_, law_pass_.resultants(), law_pass_.stamp());
    world.stage_times().add("contacts.gather", sw.seconds());
  }
}

void ContactModel::detect(World& world, bool full) {
  ++detections_;
  law_pass_.invalidate_approach();
  {
    Stopwatch sw;
    if (full) {
      detector_.pose_all(world);
      schedule_.record_poses(world);
      detector_.update_broad_phase();
    } else {
      // Margin re-detections only: pose the blocks of the flagged pairs; the pair list is unchanged.
      for (const contact::BodyPair& p : schedule_.flagged()) {
        detector_.pose(world, p.a);
        detector_.pose(world, p.b);
      }
    }
    world.stage_times().add("contacts.broad_phase", sw.seconds());
  }
  if (!full && store_.pair_index_valid() && !store_.layout_changed()) {
    // The flagged pairs' new sub-contacts are written over their ranges (or at the end of the storage).
    Stopwatch sw;
    detector_.narrow_phase(schedule_.flagged_indices());
    world.stage_times().add("contacts.narrow_phase", sw.seconds());
    write_pairs(world, schedule_.flagged_indices());
    return;
  }
  const std::vector<contact::BodyPair>& pairs = detector_.pairs();
  const std::vector<std::uint8_t>& kept = schedule_.kept_pairs(pairs);
  {
    Stopwatch sw;
    // A pair of two fixed blocks has no contact; a pair of two blocks that both stayed within the update distance
    // keeps its sub-contacts.
    detector_.narrow_phase(
        [&](std::size_t k) { return !(world.fixed(pairs[k].a) && world.fixed(pairs[k].b)) && !kept[k]; });
    world.stage_times().add("contacts.narrow_phase", sw.seconds());
  }
  // The storage is indexed by pairs: the detected pairs are written in place, as by a margin re-detection; a pair
  // the broad phase dropped leaves a hole, a new one starts empty.
  if (store_.pair_index_valid() && !store_.layout_changed()) {
    if (!store_.indexed_for(pairs)) reindex(world);
    detected_pairs_.clear();
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (!kept[k]) detected_pairs_.push_back(k);
    write_pairs(world, detected_pairs_);
    return;
  }
  Stopwatch sw;
  store_.rebuild(pairs, kept, detector_);
  world.stage_times().add("contacts.list", sw.seconds());
}

void ContactModel::write_pairs(World& world, const std::vector<std::size_t>& detected) {
  Stopwatch sw;
  store_.write_pairs(world, laws_, detector_.pairs(), detected, detector_);
  if (store_.rules_valid())
    for (std::size_t k : detected) classify_pair(world, k);
  world.stage_times().add("contacts.list", sw.seconds());
}

void ContactModel::reindex(const World& world) {
  store_.reindex(detector_.pairs());
  gather_.index(world, detector_.pairs());
  classify_pairs(world);
}

void ContactModel::index_sub_contacts(const World& world) {
  ensure_pair_index();
  store_.index_slots(world, laws_, detector_.pairs());
  gather_.index(world, detector_.pairs());
  classify_pairs(world);
}

void ContactModel::classify_pairs(const World& world) {
  const std::vector<contact::BodyPair>& pairs = detector_.pairs();
  store_.resize_rules();
  for (std::size_t k = 0; k < store_.pair_total(); ++k)
    store_.set_pair_rule(k, schedule_.pair_rule(world, store_, laws_, pairs, k));
  store_.set_rules_valid();
  law_pass_.invalidate_approach();
  gather_.classify(world, store_, laws_, pairs);
}

void ContactModel::classify_pair(const World& world, std::size_t k) {
  const std::vector<contact::BodyPair>& pairs = detector_.pairs();
  store_.set_pair_rule(k, schedule_.pair_rule(world, store_, laws_, pairs, k));
  law_pass_.invalidate_approach();
  gather_.classify(store_, laws_, pairs, k);
}

void ContactModel::replace_laws(const joints::JointSettings& joint,
                                const std::vector<joints::JointSettings>& fracture_joint) {
  if (fracture_joint.size() != settings_.fracture_joint.size())
    throw InputError("replace_laws: " + std::to_string(fracture_joint.size()) + " fracture laws for a model of " +
                     std::to_string(settings_.fracture_joint.size()));
  laws_.replace(joint, fracture_joint);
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
  s.slots = store_.export_slot_state();
  s.detected = schedule_.detected_poses();
  s.broad_phase_bounds = detector_.rebuild_bounds();
  s.broad_phase_rebuilds = detector_.broad_phase_rebuilds();
  s.counters = detector_.counters();
  s.need_detection = schedule_.detection_due();
  const LawPass::State p = law_pass_.state();
  s.first_evaluation = p.first_evaluation;
  s.detections = detections_;
  s.last_dt = p.last_dt;
  s.elastic = p.elastic;
  s.friction = p.friction;
  s.geometry = p.geometry;
  s.viscous = p.viscous;
  return s;
}

void ContactModel::import_state(const ContactModelState& s) {
  const std::size_t n = static_cast<std::size_t>(bodies_), m = s.current.size();
  const auto check = [](std::size_t size, std::size_t expected, const char* what) {
    if (size != expected)
      throw InputError(std::string("contact state array '") + what + "' has " + std::to_string(size) +
                       " entries, expected " + std::to_string(expected));
  };
  const SubContactArrays& c = s.current;
  for_each_field(c, [&](const char* what, const auto& array) { check(array.size(), m, what); });
  for_each_field(s.slots, [&](const char* what, const auto& array) { check(array.size(), m, what); });
  for_each_field(s.detected, [&](const char* what, const auto& array) { check(array.size(), n, what); });
  if (!s.broad_phase_bounds.empty()) check(s.broad_phase_bounds.size(), n, "broad_phase_bounds");
  for (std::size_t k = 0; k < m; ++k)
    if (c.a[k] < 0 || c.b[k] <= c.a[k] || static_cast<std::size_t>(c.b[k]) >= n)
      throw InputError("contact state: sub-contact " + std::to_string(k) + " names blocks " + std::to_string(c.a[k]) +
                       " and " + std::to_string(c.b[k]) + " of " + std::to_string(n));
  store_.import(c, s.slots);
  schedule_.restore(s.detected, s.need_detection);
  detector_.restore(s.broad_phase_bounds, s.broad_phase_rebuilds, s.counters);
  detections_ = s.detections;
  law_pass_.restore({s.first_evaluation, s.last_dt, s.elastic, s.friction, s.viscous, s.geometry});
  if (!store_.build_pair_index(detector_.pairs()))
    throw InputError(
        "contact state: the sub-contacts are not sorted by (block a, block b) or name a pair of blocks "
        "that is not a candidate pair of the restored broad phase");
}

}  // namespace talus::engine
