// The cut on ranks (blocks/cut_ranks.hpp): the serial cutter's steps (blocks/cut_steps.hpp) on each
// rank's pieces, with the serial order carried as a key per piece.
#include "blocks/cut_ranks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "blocks/cut_steps.hpp"
#include "blocks/cutter.hpp"
#include "core/orientation.hpp"
#include "core/timer.hpp"

namespace talus::blocks {

namespace {

using detail::CutKey;

/// Pieces per rank at which the first levels stop being cut on every rank and the pieces are shared out.
constexpr std::size_t kPiecesPerRank = 8;

struct Item {
  Polyhedron poly;
  CutKey key;
};

CutKey cat(const CutKey& a, const CutKey& b) {
  CutKey k = a;
  k.insert(k.end(), b.begin(), b.end());
  return k;
}

/// A run on more ranks than the pieces shared out would leave a rank with no blocks: bad input to mpirun.
void check_enough_pieces(std::size_t pieces, int ranks) {
  if (pieces >= std::size_t(ranks)) return;
  throw InputError("", 0, "",
                   "the cut has " + std::to_string(pieces) + " pieces to share among " + std::to_string(ranks) +
                       " ranks (a rank would get no blocks): run this case on at most " + std::to_string(pieces) +
                       " ranks");
}

/// Recursive coordinate bisection of the points `c` (weights `w`) of `idx` into ranks r0 .. r0 + nr - 1:
/// the longest axis of their bounding box, split where the weight on each side is closest to its share
/// of ranks (both sides non-empty), ties broken by index: the same owners on every rank.
void bisect(std::vector<int> idx, int r0, int nr, const std::vector<Vec3>& c, const std::vector<double>& w,
            std::vector<int>& owner) {
  if (idx.empty()) return;
  if (nr == 1 || idx.size() == 1) {
    for (int i : idx) owner[i] = r0;
    return;
  }
  Vec3 lo = c[idx[0]], hi = c[idx[0]];
  for (int i : idx) lo = lo.cwiseMin(c[i]), hi = hi.cwiseMax(c[i]);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  std::sort(idx.begin(), idx.end(),
            [&](int a, int b) { return c[a][axis] != c[b][axis] ? c[a][axis] < c[b][axis] : a < b; });
  const int na = nr / 2;
  double total = 0;
  for (int i : idx) total += w[i];
  const double target = total * na / nr;
  std::size_t best = 1;
  double acc = 0, best_gap = 1e300;
  for (std::size_t k = 1; k < idx.size(); ++k) {
    acc += w[idx[k - 1]];
    if (std::abs(acc - target) < best_gap) best_gap = std::abs(acc - target), best = k;
  }
  bisect(std::vector<int>(idx.begin(), idx.begin() + long(best)), r0, na, c, w, owner);
  bisect(std::vector<int>(idx.begin() + long(best), idx.end()), r0 + na, nr - na, c, w, owner);
}

/// Owner rank of each polyhedron: bisection of the centroids weighted by volume.
std::vector<int> owners(const std::vector<const Polyhedron*>& p, int ranks) {
  std::vector<Vec3> c;
  std::vector<double> w;
  for (const Polyhedron* q : p) {
    const MassProperties m = q->mass_properties();
    c.push_back(m.centroid);
    w.push_back(m.volume);
  }
  std::vector<int> owner(p.size(), 0), idx(p.size());
  std::iota(idx.begin(), idx.end(), 0);
  bisect(std::move(idx), 0, ranks, c, w, owner);
  return owner;
}

/// The pieces of `r` with their full keys (`outer` ++ the key within the block) into `out`.
void take_pieces(detail::FractureRounds& r, const CutKey& outer, std::vector<Item>& out) {
  for (std::size_t j = 0; j < r.pieces.size(); ++j) out.push_back({std::move(r.pieces[j]), cat(outer, r.keys[j])});
}

/// Every rank runs the first fracture rounds of each of the few `items`, until each block has its share
/// of pieces and no piece holds more than 1/ranks of its block (or half its rounds are done); then the
/// pieces are shared out and each rank runs the remaining rounds of its own.
std::vector<Item> rounds_shared_within_blocks(std::vector<Item>& items, const detail::FractureIndex& index,
                                              const std::vector<Fracture>& fractures, detail::Cutter& cutter,
                                              CutShare& out) {
  const std::size_t per_block = (kPiecesPerRank * std::size_t(out.ranks) + items.size() - 1) / items.size();
  std::vector<detail::FractureRounds> rounds;
  std::vector<CutKey> outer;
  std::size_t done_rounds = 0, all_rounds = 0;
  for (Item& it : items) {
    outer.push_back(std::move(it.key));
    detail::FractureRounds r(std::move(it.poly), index);
    r.keys = {{-1}};
    const double v0 = r.pieces[0].volume();
    const std::size_t cap = std::max(per_block, r.candidates.size() / 2);
    auto spread = [&] {
      if (r.pieces.size() < per_block) return false;
      for (const Polyhedron& p : r.pieces)
        if (p.volume() > v0 / out.ranks) return false;
      return true;
    };
    while (!r.done() && r.next < cap && !spread()) r.run(fractures, cutter, r.next + 1);
    done_rounds += r.next, all_rounds += r.candidates.size();
    rounds.push_back(std::move(r));
  }
  std::vector<const Polyhedron*> frontier;
  for (const detail::FractureRounds& r : rounds)
    for (const Polyhedron& p : r.pieces) frontier.push_back(&p);
  out.cuts_before_split = cutter.stats().cuts, out.merged_before_split = cutter.stats().slivers_merged;
  out.split = "fracture rounds (" + std::to_string(done_rounds) + " of " + std::to_string(all_rounds) + ")";
  out.shared_pieces = long(frontier.size());
  check_enough_pieces(frontier.size(), out.ranks);
  const std::vector<int> owner = owners(frontier, out.ranks);
  std::vector<Item> cut_items;
  std::size_t f = 0;
  for (std::size_t b = 0; b < rounds.size(); ++b)
    for (std::size_t j = 0; j < rounds[b].pieces.size(); ++j, ++f) {
      if (owner[f] != out.rank) continue;
      detail::FractureRounds sub(std::move(rounds[b].pieces[j]), rounds[b].keys[j], rounds[b].candidates,
                                 rounds[b].next);
      sub.run(fractures, cutter, sub.candidates.size());
      take_pieces(sub, outer[b], cut_items);
    }
  return cut_items;
}

void put(ByteWriter& w, const Polyhedron& p) {
  w.put(std::uint64_t(p.vertices().size()));
  for (const Vec3& v : p.vertices()) w.put(v.x()), w.put(v.y()), w.put(v.z());
  w.put(std::uint64_t(p.faces().size()));
  for (const Face& f : p.faces()) {
    w.put(f.loop);
    w.put(f.plane.normal.x()), w.put(f.plane.normal.y()), w.put(f.plane.normal.z()), w.put(f.plane.offset);
    w.put(f.origin), w.put(f.fracture), w.put(f.fracture_fraction);
  }
}

Polyhedron get_polyhedron(ByteReader& r) {
  std::vector<Vec3> v(std::size_t(r.get<std::uint64_t>()));
  for (Vec3& x : v) {
    const double a = r.get<double>(), b = r.get<double>(), c = r.get<double>();
    x = Vec3(a, b, c);
  }
  std::vector<Face> faces(std::size_t(r.get<std::uint64_t>()));
  for (Face& f : faces) {
    f.loop = r.get<std::vector<int>>();
    const double a = r.get<double>(), b = r.get<double>(), c = r.get<double>();
    f.plane.normal = Vec3(a, b, c);
    f.plane.offset = r.get<double>();
    f.origin = r.get<FaceOrigin>();
    f.fracture = r.get<FractureId>();
    f.fracture_fraction = r.get<double>();
  }
  return Polyhedron(std::move(v), std::move(faces));
}

}  // namespace

CutShare cut_share(const ModelSettings& s, std::uint64_t seed, int rank, int ranks) {
  const Stopwatch clock;
  CutShare out;
  out.rank = rank, out.ranks = ranks;
  Model& model = out.model;
  detail::CutStart start = detail::start_cut(s, seed, model);
  detail::Cutter cutter = detail::make_cutter(s, model);
  const std::size_t target = kPiecesPerRank * std::size_t(ranks);
  std::vector<Item> items;
  for (std::size_t i = 0; i < start.blocks.size(); ++i)
    items.push_back({std::move(start.blocks[i]), {std::int32_t(i)}});
  bool shared = false;
  auto share = [&](const std::string& where) {
    out.cuts_before_split = model.stats.cuts, out.merged_before_split = model.stats.slivers_merged;
    out.split = where, out.shared_pieces = long(items.size());
    check_enough_pieces(items.size(), ranks);
    std::vector<const Polyhedron*> p;
    for (const Item& it : items) p.push_back(&it.poly);
    const std::vector<int> owner = owners(p, ranks);
    std::vector<Item> mine;
    for (std::size_t i = 0; i < items.size(); ++i)
      if (owner[i] == rank) mine.push_back(std::move(items[i]));
    items = std::move(mine);
    shared = true;
  };
  if (items.size() >= target) share("intact domain");
  for (std::size_t k = 0; k < s.joint_sets.size(); ++k) {
    const detail::JointSetSweep sweep(model.fractures, int(k),
                                      normal_from_dip(s.joint_sets[k].dip, s.joint_sets[k].dip_direction), start);
    if (sweep.empty()) continue;
    std::vector<Item> next;
    std::vector<Polyhedron> pieces;
    for (Item& it : items) {
      pieces.clear();
      sweep.cut_block(std::move(it.poly), cutter, pieces);
      for (std::size_t j = 0; j < pieces.size(); ++j)
        next.push_back({std::move(pieces[j]), cat(it.key, {std::int32_t(j)})});
    }
    items = std::move(next);
    if (!shared && items.size() >= target) share("joint set " + std::to_string(k + 1));
  }
  const detail::FractureIndex index(model.fractures, start.domain, cutter.tolerance());
  std::vector<Item> cut_items;
  if (shared) {
    for (Item& it : items) {
      detail::FractureRounds r(std::move(it.poly), index);
      r.keys = {{-1}};
      r.run(model.fractures, cutter, r.candidates.size());
      take_pieces(r, it.key, cut_items);
    }
  } else {
    cut_items = rounds_shared_within_blocks(items, index, model.fractures, cutter, out);
  }
  if (s.domain.type == "tunnel") {
    if (!s.domain.tunnel) throw InputError("", 0, "domain.tunnel", "a tunnel domain needs a [domain.tunnel] table");
    const detail::Excavation e(tunnel_planes(*s.domain.tunnel), FaceOrigin::Excavation, cutter.tolerance());
    // Keys: kept blocks [0] ++ key; pieces of the excavation rounds [1] ++ their round key, whose rounds run
    // over the pieces of every block the excavation crosses, in serial order: [-1] ++ key to begin with.
    std::vector<Polyhedron> work;
    std::vector<CutKey> work_keys;
    for (Item& it : cut_items) {
      if (e.clear_of(it.poly)) {
        detail::set_face_fractions(it.poly, model.fractures);
        out.blocks.push_back(std::move(it.poly));
        out.keys.push_back(cat({0}, it.key));
      } else {
        work.push_back(std::move(it.poly));
        work_keys.push_back(cat({-1}, it.key));
      }
    }
    e.cut(work, &work_keys, cutter);
    for (std::size_t k = 0; k < work.size(); ++k) {
      if (e.inside(work[k])) {
        out.removed.emplace_back(cat({1}, work_keys[k]), work[k].volume());
        continue;
      }
      e.tag_surface(work[k]);  // face fractions after the sliver merge, on rank 0
      out.blocks.push_back(std::move(work[k]));
      out.keys.push_back(cat({1}, work_keys[k]));
    }
  } else {
    for (Item& it : cut_items) {
      detail::set_face_fractions(it.poly, model.fractures);
      out.blocks.push_back(std::move(it.poly));
      out.keys.push_back(std::move(it.key));
    }
  }
  out.seconds = clock.seconds();
  return out;
}

Model assemble_cut(const ModelSettings& s, std::vector<CutShare> shares) {
  Model model = std::move(shares.at(0).model);
  CutStatistics& st = model.stats;
  const long before = shares[0].cuts_before_split, merged_before = shares[0].merged_before_split;
  long cuts = before, merged = merged_before;
  std::vector<Item> items;
  std::vector<std::pair<CutKey, double>> removed;
  for (std::size_t r = 0; r < shares.size(); ++r) {
    CutShare& c = shares[r];
    const CutStatistics& own = r == 0 ? st : c.model.stats;
    cuts += own.cuts - c.cuts_before_split;
    merged += own.slivers_merged - c.merged_before_split;
    for (std::size_t j = 0; j < c.blocks.size(); ++j) items.push_back({std::move(c.blocks[j]), std::move(c.keys[j])});
    for (auto& x : c.removed) removed.push_back(std::move(x));
  }
  st.cuts = int(cuts), st.slivers_merged = int(merged);
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
  std::sort(removed.begin(), removed.end());
  for (const auto& x : removed) st.excavated_volume += x.second;
  detail::Cutter cutter = detail::make_cutter(s, model);
  std::vector<Polyhedron> blocks, near;
  for (Item& it : items) {
    if (s.domain.type == "tunnel" && it.key.at(0) == 1) near.push_back(std::move(it.poly));
    else blocks.push_back(std::move(it.poly));
  }
  if (s.domain.type == "tunnel") {
    if (!(st.excavated_volume > 0))
      throw InputError("", 0, "domain.tunnel.center", "the tunnel does not pass through the domain");
    if (cutter.merges()) detail::merge_slivers(near, cutter);
    for (Polyhedron& p : near) {
      detail::set_face_fractions(p, model.fractures);
      blocks.push_back(std::move(p));
    }
    if (blocks.empty())
      throw InputError("", 0, "domain.tunnel",
                       "the tunnel removes the whole domain: its section is larger than the domain's cross-section");
  }
  double seconds = 0;
  for (const CutShare& c : shares) seconds = std::max(seconds, c.seconds);
  detail::finish_model(model, std::move(blocks), cutter, seconds);
  return model;
}

Bytes encode(const CutShare& c) {
  ByteWriter w;
  w.put(std::int32_t(c.rank)), w.put(std::int32_t(c.ranks));
  w.put(std::int64_t(c.model.stats.cuts)), w.put(std::int64_t(c.model.stats.slivers_merged));
  w.put(std::uint64_t(c.blocks.size()));
  for (std::size_t j = 0; j < c.blocks.size(); ++j) put(w, c.blocks[j]), w.put(c.keys[j]);
  w.put(std::uint64_t(c.removed.size()));
  for (const auto& [key, volume] : c.removed) w.put(key), w.put(volume);
  w.put(std::int64_t(c.cuts_before_split)), w.put(std::int64_t(c.merged_before_split));
  w.put(c.split), w.put(std::int64_t(c.shared_pieces)), w.put(c.seconds);
  return w.take();
}

CutShare decode_cut_share(std::span<const std::byte> b) {
  ByteReader r(b);
  CutShare c;
  c.rank = r.get<std::int32_t>(), c.ranks = r.get<std::int32_t>();
  c.model.stats.cuts = int(r.get<std::int64_t>());
  c.model.stats.slivers_merged = int(r.get<std::int64_t>());
  const auto n = std::size_t(r.get<std::uint64_t>());
  for (std::size_t j = 0; j < n; ++j) {
    c.blocks.push_back(get_polyhedron(r));
    c.keys.push_back(r.get<std::vector<std::int32_t>>());
  }
  const auto m = std::size_t(r.get<std::uint64_t>());
  for (std::size_t j = 0; j < m; ++j) {
    std::vector<std::int32_t> key = r.get<std::vector<std::int32_t>>();
    c.removed.emplace_back(std::move(key), r.get<double>());
  }
  c.cuts_before_split = long(r.get<std::int64_t>()), c.merged_before_split = long(r.get<std::int64_t>());
  c.split = r.get<std::string>(), c.shared_pieces = long(r.get<std::int64_t>()), c.seconds = r.get<double>();
  return c;
}

Model cut_on_ranks(const ModelSettings& s, std::uint64_t seed, const Comm& comm, RankCutReport* report) {
  const Stopwatch clock;
  CutShare mine;
  comm.collectively([&] { mine = cut_share(s, seed, comm.rank(), comm.size()); });
  const std::vector<Bytes> parts = comm.gather(comm.root() ? Bytes{} : encode(mine), 0);
  Model model;
  comm.collectively([&] {
    if (report) report->split = mine.split, report->shared_pieces = mine.shared_pieces;
    if (report) report->cuts_before_split = mine.cuts_before_split;
    if (!comm.root()) {  // the fractures and the tolerance; the blocks are rank 0's
      model.fractures = std::move(mine.model.fractures);
      model.tolerance = mine.model.tolerance;
      model.stats.intact_volume = mine.model.stats.intact_volume;
      return;
    }
    std::vector<CutShare> shares;
    shares.push_back(std::move(mine));
    for (int r = 1; r < comm.size(); ++r) shares.push_back(decode_cut_share(parts[std::size_t(r)]));
    if (report)
      for (const CutShare& c : shares) {
        report->blocks_per_rank.push_back(long(c.blocks.size()));
        report->seconds_per_rank.push_back(c.seconds);
      }
    model = assemble_cut(s, std::move(shares));
    model.stats.cut_seconds = clock.seconds();
  });
  return model;
}

}  // namespace talus::blocks
