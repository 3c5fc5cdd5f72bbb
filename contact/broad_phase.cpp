#include "contact/broad_phase.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace talus::contact {

using blocks::Aabb;

bool BroadPhase::update(const std::vector<Aabb>& bounds) {
  const double half = 0.5 * settings_.interaction_range;
  bool rebuild = stored_.size() != bounds.size();
  for (std::size_t i = 0; i < bounds.size() && !rebuild; ++i) {
    const bool inside = ((bounds[i].min.array() - half) >= stored_[i].min.array()).all() &&
        ((bounds[i].max.array() + half) <= stored_[i].max.array()).all();
    rebuild = !inside;
  }
  if (!rebuild) return false;
  const double grow = half + settings_.skin;
  stored_.resize(bounds.size());
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    stored_[i].min = bounds[i].min.array() - grow;
    stored_[i].max = bounds[i].max.array() + grow;
  }
  pairs_.clear();
  find_pairs(stored_, pairs_);
  sort_pairs();
  ++rebuilds_;
  return true;
}

void BroadPhase::sort_pairs() {
  // Counting sort by a, then a small sort of each a's partners: O(pairs) for bounded neighbour counts.
  // The buffers are members so that a rebuild allocates (and page-faults) nothing once warm.
  const std::size_t n = stored_.size();
  std::vector<std::size_t>& start = sort_start_;
  start.assign(n + 1, 0);
  for (const BodyPair& p : pairs_) ++start[std::size_t(p.a) + 1];
  for (std::size_t i = 1; i <= n; ++i) start[i] += start[i - 1];
  std::vector<BodyPair>& sorted = sort_buffer_;
  sorted.resize(pairs_.size());
  sort_fill_.assign(start.begin(), start.end() - 1);
  for (const BodyPair& p : pairs_) sorted[sort_fill_[std::size_t(p.a)]++] = p;
  for (std::size_t i = 0; i < n; ++i)
    std::sort(sorted.begin() + std::ptrdiff_t(start[i]), sorted.begin() + std::ptrdiff_t(start[i + 1]));
  pairs_.swap(sorted);
}

namespace {

class BruteForce final : public BroadPhase {
 public:
  using BroadPhase::BroadPhase;

 protected:
  void find_pairs(const std::vector<Aabb>& boxes, std::vector<BodyPair>& out) override {
    const int n = int(boxes.size());
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (boxes[i].overlaps(boxes[j])) out.push_back({i, j});
  }
};

/// Uniform grid, cell edge = median box extent. A box is entered in every cell it touches; a pair is
/// reported only by the cell that holds the lower corner of the two boxes' intersection, so each pair is
/// found once without a hash set. Unbounded boxes and boxes spanning more than kMaxSpan cells along an
/// axis are tested against every box instead.
class CellGrid final : public BroadPhase {
 public:
  using BroadPhase::BroadPhase;

 protected:
  void find_pairs(const std::vector<Aabb>& boxes, std::vector<BodyPair>& out) override {
    constexpr int kMaxSpan = 4;
    const int n = int(boxes.size());
    std::vector<double>& extent = extent_;
    extent.clear();
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    for (const Aabb& b : boxes) {
      const Vec3 s = b.size();
      if (s.allFinite() && b.min.allFinite()) {
        extent.push_back(s.maxCoeff());
        lo = lo.cwiseMin(b.min);
      }
    }
    if (extent.empty()) {  // nothing bounded: all against all
      large_.resize(n);
      for (int i = 0; i < n; ++i) large_[i] = i;
      test_large(boxes, out);
      return;
    }
    std::nth_element(extent.begin(), extent.begin() + extent.size() / 2, extent.end());
    double cell = extent[extent.size() / 2];
    if (!(cell > 0)) cell = 1.0;
    const double inv = 1.0 / cell;
    entries_.clear();
    large_.clear();
    first_cell_.resize(std::size_t(n));
    constexpr std::int64_t kAxis = std::int64_t(1) << 21;
    for (int i = 0; i < n; ++i) {
      const Aabb& b = boxes[i];
      if (!(b.min.allFinite() && b.max.allFinite() && (b.max.array() >= b.min.array()).all())) {
        if (b.min.array().isNaN().any() || b.max.array().isNaN().any()) continue;  // a NaN box overlaps nothing
        large_.push_back(i);
        continue;
      }
      std::int64_t c0[3], c1[3];
      bool big = false;
      for (int k = 0; k < 3; ++k) {
        c0[k] = std::int64_t(std::floor((b.min[k] - lo[k]) * inv));
        c1[k] = std::int64_t(std::floor((b.max[k] - lo[k]) * inv));
        big = big || c1[k] - c0[k] >= kMaxSpan || c1[k] >= kAxis;
      }
      if (big) {
        large_.push_back(i);
        continue;
      }
      first_cell_[std::size_t(i)] = {c0[0], c0[1], c0[2]};
      for (std::int64_t x = c0[0]; x <= c1[0]; ++x)
        for (std::int64_t y = c0[1]; y <= c1[1]; ++y)
          for (std::int64_t z = c0[2]; z <= c1[2]; ++z)
            entries_.push_back({std::uint64_t((x << 42) | (y << 21) | z), i});
    }
    // Group the entries by cell: counting sort over the dense cell index when the grid is not much larger
    // than the number of entries (dense assemblies), a comparison sort otherwise (sparse scenes).
    std::int64_t dims[3] = {1, 1, 1};
    for (const Entry& e : entries_) {
      dims[0] = std::max<std::int64_t>(dims[0], std::int64_t(e.key >> 42) + 1);
      dims[1] = std::max<std::int64_t>(dims[1], std::int64_t((e.key >> 21) & (kAxis - 1)) + 1);
      dims[2] = std::max<std::int64_t>(dims[2], std::int64_t(e.key & (kAxis - 1)) + 1);
    }
    const double cells = double(dims[0]) * double(dims[1]) * double(dims[2]);
    if (cells <= 4.0 * double(entries_.size()) + 1024.0) {
      const auto dense = [&](std::uint64_t key) {
        return std::size_t(((std::int64_t(key >> 42) * dims[1]) + std::int64_t((key >> 21) & (kAxis - 1))) * dims[2] +
                           std::int64_t(key & (kAxis - 1)));
      };
      start_.assign(std::size_t(cells) + 1, 0);
      for (const Entry& e : entries_) ++start_[dense(e.key) + 1];
      for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
      sorted_.resize(entries_.size());
      fill_.assign(start_.begin(), start_.end() - 1);
      for (const Entry& e : entries_) sorted_[fill_[dense(e.key)]++] = e;  // bodies stay ascending per cell
      entries_.swap(sorted_);
    } else {
      std::sort(entries_.begin(), entries_.end(),
                [](const Entry& p, const Entry& q) { return p.key < q.key || (p.key == q.key && p.body < q.body); });
    }
    const std::size_t m = entries_.size();
    for (std::size_t s = 0; s < m;) {
      std::size_t e = s + 1;
      while (e < m && entries_[e].key == entries_[s].key) ++e;
      const std::uint64_t key = entries_[s].key;
      for (std::size_t p = s; p < e; ++p) {
        const Aabb& bp = boxes[entries_[p].body];
        const std::array<std::int64_t, 3>& cp = first_cell_[std::size_t(entries_[p].body)];
        for (std::size_t q = p + 1; q < e; ++q) {
          const Aabb& bq = boxes[entries_[q].body];
          if (!bp.overlaps(bq)) continue;
          // The cell of the intersection's lower corner max(min_p, min_q) is the larger of the two boxes'
          // first cells on each axis (the cell index floor((x - lo) / cell) is monotone in x).
          const std::array<std::int64_t, 3>& cq = first_cell_[std::size_t(entries_[q].body)];
          const std::uint64_t cx = std::uint64_t(std::max(cp[0], cq[0]));
          const std::uint64_t cy = std::uint64_t(std::max(cp[1], cq[1]));
          const std::uint64_t cz = std::uint64_t(std::max(cp[2], cq[2]));
          if (((cx << 42) | (cy << 21) | cz) != key) continue;
          out.push_back({entries_[p].body, entries_[q].body});  // bodies ascending within a cell
        }
      }
      s = e;
    }
    test_large(boxes, out);
  }

 private:
  struct Entry {
    std::uint64_t key;
    BodyId body;
  };
  void test_large(const std::vector<Aabb>& boxes, std::vector<BodyPair>& out) {
    if (large_.empty()) return;
    std::vector<char>& is_large = is_large_;
    is_large.assign(boxes.size(), 0);
    for (int i : large_) is_large[i] = 1;
    for (int i : large_)
      for (int j = 0; j < int(boxes.size()); ++j) {
        if (j == i || (is_large[j] && j < i)) continue;
        if (boxes[i].overlaps(boxes[j])) out.push_back({std::min(i, j), std::max(i, j)});
      }
  }
  // Scratch kept between rebuilds (no allocation once warm).
  std::vector<Entry> entries_, sorted_;
  std::vector<std::size_t> start_, fill_;
  std::vector<double> extent_;
  std::vector<int> large_;
  std::vector<char> is_large_;
  std::vector<std::array<std::int64_t, 3>> first_cell_;  // per box: its lowest cell on each axis
};

}  // namespace

std::unique_ptr<BroadPhase> make_cell_grid(BroadPhaseSettings s) { return std::make_unique<CellGrid>(s); }
std::unique_ptr<BroadPhase> make_brute_force(BroadPhaseSettings s) { return std::make_unique<BruteForce>(s); }
std::unique_ptr<BroadPhase> make_broad_phase(BroadPhaseSettings s) {
  switch (s.kind) {
    case BroadPhaseKind::CellGrid: return make_cell_grid(s);
    case BroadPhaseKind::DynamicAabbTree: return make_aabb_tree(s);
    case BroadPhaseKind::BruteForce: return make_brute_force(s);
  }
  return make_cell_grid(s);
}

}  // namespace talus::contact
