#include "engine/sub_contact_store.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "joints/point_contact.hpp"

namespace talus::engine {

namespace {

/// Copies entries [from, from + count) of every per-slot array of `src` to `dst` at `to`.
void copy_slots(const SubContactArrays& src, std::size_t from, std::size_t count, SubContactArrays& dst,
                std::size_t to) {
  for_each_field_pair(src, dst, [&](const char*, const auto& x, auto& y) {
    std::copy(x.begin() + static_cast<std::ptrdiff_t>(from), x.begin() + static_cast<std::ptrdiff_t>(from + count),
              y.begin() + static_cast<std::ptrdiff_t>(to));
  });
}

}  // namespace

void SubContactArrays::clear() { resize(0); }

void SubContactArrays::reserve(std::size_t n) {
  for_each_field(*this, [n](const char*, auto& v) { v.reserve(n); });
}

void SubContactArrays::resize(std::size_t n) {
  for_each_field(*this, [n](const char*, auto& v) { v.resize(n); });
}

double pair_effective_mass(const World& world, BodyId a, BodyId b) {
  const double ma = world.fixed(a) ? 0.0 : world.inertial_mass(a), mb = world.fixed(b) ? 0.0 : world.inertial_mass(b);
  return (ma > 0 && mb > 0) ? ma * mb / (ma + mb) : std::max(ma, mb);
}

SubContactArea::SubContactArea(const World& world, double fraction) : fraction_(fraction) {
  const int n = world.body_count();
  for (BodyId i = 0; i < n; ++i) volume_.push_back(world.local_shape(i).volume());
  // Point-contact area of block i against a block at least as large; computed at detection (where a bad
  // fraction or volume throws) for the blocks where it is not defined.
  point_area_.assign(static_cast<std::size_t>(n), 0.0);
  if (fraction > 0.0 && fraction <= 1.0)
    for (BodyId i = 0; i < n; ++i)
      if (volume_[i] > 0.0 && std::isfinite(volume_[i]))
        point_area_[static_cast<std::size_t>(i)] = joints::point_contact_area(volume_[i], volume_[i], fraction);
}

double SubContactArea::operator()(const contact::Manifold& m, const contact::SubContact& sc) const {
  // Coplanar faces: the weight is the area, 0 where the polygon degenerated (continuous with the narrowing
  // strip it came from; an equivalent area there jumped the stiffness by orders of magnitude).
  if (sc.area > 0.0 || m.coplanar) return sc.area;
  const double pa = point_area_[static_cast<std::size_t>(m.a)], pb = point_area_[static_cast<std::size_t>(m.b)];
  // point_contact_area(V_a, V_b) is that of the smaller block (std::min: a unless V_b < V_a).
  if (pa > 0.0 && pb > 0.0) return volume_[m.b] < volume_[m.a] ? pb : pa;
  return joints::point_contact_area(volume_[m.a], volume_[m.b], fraction_);
}

SubContactStore::SubContactStore(const World& world, double point_contact_area_fraction, bool split_layout)
    : area_(world, point_contact_area_fraction), splits_(split_layout) {}

template <class In, class Copy>
std::size_t SubContactStore::for_each_run(In&& in, std::size_t to, Copy&& copy) const {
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

const SubContactArrays& SubContactStore::sub_contacts() const {
  if (compact_) return current_;
  if (!view_valid_) {
    view_ = SubContactArrays{};
    view_.resize(live_);
    for_each_run(
        [](std::size_t) { return true; }, 0,
        [&](std::size_t from, std::size_t count, std::size_t to) { copy_slots(current_, from, count, view_, to); });
    view_valid_ = true;
  }
  return view_;
}

void SubContactStore::write_sub_contact_geometry(const contact::Manifold& m, const contact::SubContact& sc,
                                                 std::size_t s) {
  current_.type[s] = m.type;
  current_.point[s] = sc.point;
  current_.normal[s] = m.normal;
  current_.area[s] = area_(m, sc);
  current_.overlap[s] = -sc.gap;
  current_.normal_margin[s] = m.normal_margin;
  current_.drift[s] = 0.0;
}

std::size_t SubContactStore::write_detected(const contact::Manifold& m, const Slots& old, std::size_t s) {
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
    for (; j < old.count && old.feature[j] < sc.feature; ++j) dropped_ -= old.elastic[j];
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
  for (; j < old.count; ++j) dropped_ -= old.elastic[j];
  return s;
}

bool SubContactStore::same_features(const contact::Manifold& m, std::size_t begin) {
  detected_order_.resize(m.points.size());
  std::iota(detected_order_.begin(), detected_order_.end(), 0);
  std::sort(detected_order_.begin(), detected_order_.end(),
            [&](int x, int y) { return m.points[x].feature < m.points[y].feature; });
  for (std::size_t i = 0; i < detected_order_.size(); ++i)
    if (m.points[static_cast<std::size_t>(detected_order_[i])].feature != current_.feature[begin + i]) return false;
  return true;
}

void SubContactStore::write_geometry(const contact::Manifold& m, std::size_t s) {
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

bool SubContactStore::build_pair_index(const std::vector<contact::BodyPair>& pairs) {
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

void SubContactStore::index_chunks() {
  // Chunk c of the energy sums starts at sub-contact kEnergyChunk c of the list in key order (pair order).
  chunk_start_.clear();
  std::size_t logical = 0;
  for (std::size_t k = 0; k < pair_count_.size(); ++k) {
    const std::size_t count = pair_count_[k];
    // Chunk boundaries in [logical, logical + count).
    for (std::size_t next = (logical + kEnergyChunk - 1) / kEnergyChunk * kEnergyChunk; next < logical + count;
         next += kEnergyChunk)
      chunk_start_.push_back({k, next - logical});
    logical += count;
  }
}

void SubContactStore::compact(bool split) {
  reserve_storage(live_);  // the list has grown since the last full detection: room again, before the copy
  // Copy the list into the other buffer (with the per-slot arrays of the law pass): in key order, or split in
  // two groups, each in pair order: first the pairs that the law pass evaluates, then those of the approach
  // rule, whose slots it only advances the drift of. Interleaved, the approach pairs' slots (45 % of the slots
  // of a freshly cut mass, docs/engine.md, "Split layout") sit between the evaluated ones in every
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
    copy_slots(current_, from, n, previous_, to);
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

void SubContactStore::reserve_storage(std::size_t count) {
  // Between compactions the storage grows at its end (write_pairs, up to 1/32 of the list plus the pairs of
  // one detection), and compact() copies it into the other buffer. Both get that room here, at a full
  // detection, with their pages touched now: otherwise a growth past the capacity reallocates every array
  // (a copy of the list plus the page faults of the new one: twice in the RockMass 22^3 benchmark window,
  // 45-51 ms each), the first compaction writes into fresh memory, and the growing end faults in huge pages
  // (core/huge_pages.hpp) during the steps.
  // A quarter more than the list, renewed only once less than a sixteenth is left (growth between compactions
  // is at most 1/32 plus one detection's pairs).
  const std::size_t need = count + count / 16 + 4 * kEnergyChunk, room = count + count / 4 + 4 * kEnergyChunk;
  if (current_.history.capacity() >= need && previous_.history.capacity() >= need) return;
  // Capacity `room` with its pages touched, each array's size and contents unchanged.
  const auto touch = [room](auto& x) {
    const std::size_t size = x.size();
    x.reserve(room);
    x.resize(room);
    x.resize(size);
  };
  for_each_field(current_, [&](const char*, auto& x) { touch(x); });
  for_each_field(previous_, [&](const char*, auto& x) { touch(x); });
  touch(normal_old_), touch(area_old_), touch(elastic_old_), touch(effective_mass_), touch(law_of_), touch(fresh_);
  touch(keep_), touch(previous_normal_old_), touch(previous_effective_mass_), touch(previous_law_of_);
  touch(previous_fresh_), touch(previous_keep_);
}

void SubContactStore::rebuild(const std::vector<contact::BodyPair>& pairs, const std::vector<std::uint8_t>& kept,
                              const ContactDetector& detector) {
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
    if (kept[k]) {
      const std::size_t e = previous_range(j, pairs[k]);
      count += e - j;
      j = e;
    } else if (detector.hit(k)) {
      count += detector.manifold(k).points.size();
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
  // order as reindex() does, so that both paths book the same sum bit for bit (checkpoint restarts
  // take this path at their first detection, the uninterrupted run write_pairs()).
  for (std::size_t q = 0, k = 0; q < previous_.size(); ++q) {
    const contact::BodyPair old_pair{previous_.a[q], previous_.b[q]};
    while (k < pairs.size() && pairs[k] < old_pair) ++k;
    if (k == pairs.size() || !(pairs[k] == old_pair)) dropped_ -= previous_.elastic[q];
  }
  std::size_t s = 0, j = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pair_begin_[k] = s;
    pair_count_[k] = 0;
    if (kept[k]) {
      const std::size_t e = previous_range(j, pairs[k]);
      copy_slots(previous_, j, e - j, current_, s);  // with the outputs: see LawPass, inert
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
    if (!detector.hit(k)) {
      // A pair that separated: its springs take their energy with them (as write_pairs() books it).
      const std::size_t e = previous_range(j, pairs[k]);
      for (std::size_t q = j; q < e; ++q) dropped_ -= previous_.elastic[q];
      j = e;
      continue;
    }
    const contact::Manifold& m = detector.manifold(k);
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
  split_pending_ = splits_;
  reserve_storage(s);  // the old list in previous_ is no longer read
  index_chunks();
  indexed_pairs_ = pairs;
  pair_index_valid_ = true;
  layout_changed_ = true;
  pair_rule_valid_ = false;  // the rules are set again once the law indices are rebuilt
}

void SubContactStore::keep_touched() {
  // A rebuild would give them keep 1, fresh 0 and their normal as the previous one.
  for (const std::array<std::size_t, 2>& t : touched_)
    for (std::size_t s = t[0]; s < t[1]; ++s) {
      keep_[s] = 1;
      fresh_[s] = 0;
      normal_old_[s] = current_.normal[s];
    }
  touched_.clear();
}

void SubContactStore::write_pairs(const World& world, const ContactLaws& laws,
                                  const std::vector<contact::BodyPair>& pairs, const std::vector<std::size_t>& detected,
                                  const ContactDetector& detector) {
  keep_touched();
  // Holes left by earlier re-detections, and the pairs moved to the end of the storage (which the law pass
  // reads out of order): compact once they are 1/32 of the list. Measured on RockMass 22^3 at d = 1 mm
  // (about 1,200 slots move per step): 1/4 45 % slower law pass, 1/8 and 1/16 10 %, 1/64 and 1/128 spend
  // more in the copies (docs/engine.md, "Storage").
  // With a geometry update distance (the incremental path) the compaction splits the layout (compact()), and
  // the first one after a detection that rebuilt the list in key order comes at once.
  if (split_pending_ || current_.size() > live_ + live_ / 32 + kEnergyChunk) {
    compact(splits_);
    split_pending_ = false;
  }
  // A pair with no more sub-contacts than before is written over its range (leaving a hole at its end if
  // it has fewer); one with more moves to new slots at the end of the storage (its old range becomes a
  // hole). The list in key order is the pairs' ranges in pair order (sub_contacts(), export_state()).
  const auto new_count = [&](std::size_t k) {
    return detector.hit(k) ? detector.manifold(k).points.size() : std::size_t{0};
  };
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
    if (count > 0 && count == old && same_features(detector.manifold(k), begin)) {
      // The same features as before (the common case): only the geometry changes, the histories stay.
      write_geometry(detector.manifold(k), begin);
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
      for (double e : old_elastic_) dropped_ -= e;  // the pair separated
      continue;
    }
    const std::size_t last = write_detected(
        detector.manifold(k),
        Slots{old_feature_.data(), old_normal_.data(), old_history_.data(), old_area_.data(), old_elastic_.data(), old},
        first);
    const double mass = pair_effective_mass(world, pairs[k].a, pairs[k].b);
    for (std::size_t s = first; s < last; ++s) {
      law_of_[s] = laws.law_of(current_.a[s], current_.b[s], current_.feature[s]);
      effective_mass_[s] = mass;
    }
    if (count > old) tail = last;
    touched_.push_back({first, last});
  }
  index_chunks();
}

void SubContactStore::reindex(const std::vector<contact::BodyPair>& pairs) {
  // A pair the broad phase dropped leaves a hole; its springs take their energy with them.
  const auto drop_pair = [&](std::size_t j) {
    for (std::size_t s = pair_begin_[j]; s < pair_begin_[j] + pair_count_[j]; ++s) dropped_ -= current_.elastic[s];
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
}

void SubContactStore::index_slots(const World& world, const ContactLaws& laws,
                                  const std::vector<contact::BodyPair>& pairs) {
  law_of_.resize(current_.size());
  effective_mass_.resize(current_.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const double mass = pair_effective_mass(world, pairs[k].a, pairs[k].b);
    for (std::size_t s = pair_begin_[k]; s < pair_begin_[k] + pair_count_[k]; ++s) {
      law_of_[s] = laws.law_of(current_.a[s], current_.b[s], current_.feature[s]);
      effective_mass_[s] = mass;
    }
  }
  layout_changed_ = false;
}

SlotState SubContactStore::export_slot_state() const {
  SlotState s;
  if (compact_) {
    s.normal_old.assign(normal_old_.begin(), normal_old_.end());
    s.fresh.assign(fresh_.begin(), fresh_.end());
    s.keep.assign(keep_.begin(), keep_.end());
    return s;
  }
  for (std::size_t k = 0; k < pair_count_.size(); ++k)
    for (std::size_t t = pair_begin_[k]; t < pair_begin_[k] + pair_count_[k]; ++t) {
      s.normal_old.push_back(normal_old_[t]);
      s.fresh.push_back(fresh_[t]);
      s.keep.push_back(keep_[t]);
    }
  return s;
}

void SubContactStore::import(const SubContactArrays& list, const SlotState& flags) {
  current_ = list;
  normal_old_.assign(flags.normal_old.begin(), flags.normal_old.end());
  fresh_.assign(flags.fresh.begin(), flags.fresh.end());
  keep_.assign(flags.keep.begin(), flags.keep.end());
  layout_changed_ = true;  // law indices, reduced masses and pair rules are rebuilt for the new list
  split_ = false;
  pair_rule_valid_ = false;
  exceeded_valid_ = false;  // the re-detection tests are evaluated on the restored list
}

}  // namespace talus::engine
