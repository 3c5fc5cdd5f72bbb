#pragma once
/// The steps of the cutter (blocks/cutter.cpp), shared by the serial cut() and the cut on ranks
/// (blocks/cut_ranks.cpp): both run the same code on each block, so they make the same blocks. Internal to
/// blocks/; not part of the API.
///
/// Every step works block by block, and a block's pieces depend on that block alone; the order of the
/// model's blocks is recorded, for the cut on ranks, as a key per piece (CutKey), compared
/// lexicographically.
#include <cstdint>
#include <vector>

#include "blocks/model.hpp"
#include "blocks/settings.hpp"

namespace talus::blocks::detail {

/// Position of a piece in the serial cut's order. Joint sets append the index of a piece among the
/// outputs of its parent; the fracture and excavation rounds keep the slot of a cut piece for its part
/// below the plane and append the part above, which gets the key [round] ++ parent's key, the pieces
/// present when the rounds begin getting [-1] ++ their key: slots then sort as the keys do.
using CutKey = std::vector<std::int32_t>;

/// Cuts blocks by fractures and planes, applying the sliver rule to every cut.
class Cutter {
 public:
  Cutter(double tol, double min_volume, double max_aspect, SliverAction action, CutStatistics& stats)
      : tol_(tol), min_volume_(min_volume), max_aspect_(max_aspect), action_(action), stats_(stats) {}

  double tolerance() const { return tol_; }
  bool merges() const { return action_ == SliverAction::Uncut; }
  void count_merge() { ++stats_.slivers_merged; }
  CutStatistics& stats() { return stats_; }
  bool is_sliver(const Polyhedron& p) const;

  /// Splits `b` by `plane`; the cut faces get `origin`, `fracture` and `fraction`. With `finite`
  /// (disc, polygon) the cut is kept only if the fracture covers part of the cut face. Returns false
  /// (and leaves `r` meaningless) if the block is not cut.
  bool cut(const Polyhedron& b, const Plane& plane, FaceOrigin origin, const Fracture* fracture, bool allow_uncut,
           SplitResult& r);

 private:
  double tol_, min_volume_, max_aspect_;
  SliverAction action_;
  CutStatistics& stats_;
};

/// What both cuts start from: the tolerance, the intact blocks, the fractures, the domain bounds.
struct CutStart {
  double tolerance = 0.0;
  std::vector<Polyhedron> blocks;  ///< the intact domain
  Aabb domain;                     ///< bounds of the intact blocks
  Vec3 centre = Vec3::Zero();      ///< of `domain`
  double radius = 0.0;             ///< of the sphere about `centre` holding `domain` (+ tolerance)
};
/// Checks the settings, builds the intact domain, draws the fractures into `model` (tolerance,
/// fractures, intact volume) and refuses a joint-set arrangement above cut.max_blocks.
CutStart start_cut(const ModelSettings& s, std::uint64_t seed, Model& model);
/// The Cutter of `s` for `model` (thresholds from the intact volume), counting into model.stats.
Cutter make_cutter(const ModelSettings& s, Model& model);

/// One joint set's planes sorted for a sweep along the set's mean normal `m`: each block meets only the
/// planes whose extent along m overlaps its own, found by binary search.
class JointSetSweep {
 public:
  JointSetSweep(const std::vector<Fracture>& fractures, int set, const Vec3& m, const CutStart& start);
  /// Appends the pieces of `block` cut by the set's planes to `out`.
  void cut_block(Polyhedron block, Cutter& cutter, std::vector<Polyhedron>& out) const;
  bool empty() const { return spans_.empty(); }

 private:
  struct Span {
    double a, b;
    int fracture;
  };
  const std::vector<Fracture>& fractures_;
  Vec3 m_;
  std::vector<Span> spans_;
  double width_ = 0.0;
};

/// Uniform grid over the bounding boxes of the fractures that are not joint-set planes (they do not
/// change while cutting); unbounded ones (explicit persistent planes) are kept in a global list.
class FractureIndex {
 public:
  FractureIndex(const std::vector<Fracture>& fractures, const Aabb& domain, double tol);
  /// Ids of the fractures whose bounding box may overlap `b`, ascending (= cutting order).
  void query(const Aabb& b, std::vector<int>& out) const;

 private:
  template <class F>
  void for_cells(const Aabb& b, F&& f) const;
  Vec3 lo_;
  double h_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<int>> cells_;
  std::vector<int> global_;
};

/// The cuts of the pieces of one block by the explicit and DFN fractures that meet the block, one round
/// per candidate fracture in id order: a piece the round cuts keeps its slot for the part below the
/// plane, the part above is appended. With keys (not empty, one per piece) the appended piece's key
/// is [round] ++ its parent's.
struct FractureRounds {
  std::vector<Polyhedron> pieces;
  std::vector<Aabb> bounds;
  std::vector<CutKey> keys;     ///< empty: not tracked
  std::vector<int> candidates;  ///< fracture ids, ascending
  std::size_t next = 0;         ///< the next round (index into candidates)

  FractureRounds(Polyhedron block, const FractureIndex& index);
  /// A piece of a block whose rounds are under way: that block's `candidates`, from round `next` on.
  FractureRounds(Polyhedron piece, CutKey key, std::vector<int> candidates, std::size_t next);
  /// Runs rounds `next` .. `until` - 1.
  void run(const std::vector<Fracture>& fractures, Cutter& cutter, std::size_t until);
  bool done() const { return next >= candidates.size(); }
};

/// Removing the convex region E = {x : n_i.x <= d_i for every plane} from blocks (a tunnel, the air in
/// front of a slope with a toe). Blocks crossing the boundary of E are cut by the plane of each face of
/// E they meet, repeated until no cut is possible, so every piece is inside or outside E; pieces inside
/// are removed. Faces of the kept pieces on a face of E get `surface`; the other faces these cuts made
/// are Construction faces (bonded rock).
class Excavation {
 public:
  Excavation(std::vector<Plane> planes, FaceOrigin surface, double tol)
      : planes_(std::move(planes)), surface_(surface), tol_(tol) {}
  /// The block lies wholly outside some plane of E: untouched.
  bool clear_of(const Polyhedron& p) const;
  /// Cuts the pieces of `work` by the planes of E (rounds: every plane in turn, repeated while a cut is
  /// made), appending the parts above; with keys (one per piece) as FractureRounds does.
  void cut(std::vector<Polyhedron>& work, std::vector<CutKey>* keys, Cutter& cutter) const;
  /// The piece lies in E (its centroid does): removed.
  bool inside(const Polyhedron& p) const;
  /// Gives the faces of a kept piece that lie on a face of E the origin `surface`.
  void tag_surface(Polyhedron& p) const;

 private:
  std::vector<Plane> planes_;
  FaceOrigin surface_;
  double tol_;
};

/// Merges each sliver in `pieces` into a neighbour sharing a face with it when their union is convex:
/// the convex hull of both vertex sets has the volume of the two (within tol x hull area). The merged
/// block takes, for each of its faces, the attributes of the coplanar original face of largest area.
/// Slivers with no such neighbour stay (and are reported by cut()).
void merge_slivers(std::vector<Polyhedron>& pieces, Cutter& cutter);

/// Open-fracture fraction of every fracture face of `b` from its own polygon (a face split by later cuts
/// inherits its parent's value until then).
void set_face_fractions(Polyhedron& b, const std::vector<Fracture>& fractures);
/// model.blocks = `blocks`; volumes, face count, slivers and cut time into model.stats.
void finish_model(Model& model, std::vector<Polyhedron> blocks, const Cutter& cutter, double seconds);

}  // namespace talus::blocks::detail
