#pragma once
/// The cut model: convex blocks with faces tagged by the fracture that made them, and the fractures.
#include <cstdint>
#include <limits>
#include <vector>

#include "blocks/polyhedron.hpp"

namespace talus::blocks {

/// Extent of a fracture within its plane.
enum class FractureShape : std::int8_t {
  Persistent = 0,  ///< the whole plane is open fracture
  Disc = 1,        ///< a disc of `radius` about `center`
  Polygon = 2,     ///< the convex polygon `polygon`
  Patches = 3,     ///< a joint-set plane of persistence < 1: one square patch per cell (docs/blocks.md)
};

/// One fracture plane instance (a plane of a joint set, an explicit disc, a DFN disc).
struct Fracture {
  FractureId id = -1;
  int joint_set = -1;          ///< index into ModelSettings::joint_sets, or -1 for explicit / DFN fractures
  Plane plane;                 ///< unit normal is the upward normal of the fracture
  Vec3 center = Vec3::Zero();  ///< centre of a finite fracture; a point on the plane otherwise [m]
  double radius = std::numeric_limits<double>::infinity();  ///< disc radius; infinity = persistent [m]
  double aperture = 1e-4;                                   ///< [m]
  FractureShape shape = FractureShape::Persistent;
  std::vector<Vec3> polygon;  ///< vertices of a Polygon fracture, counter-clockwise about `plane.normal` [m]
  int dfn = -1;               ///< index into ModelSettings::dfn for DFN discs, else -1
  // Patches model (shape == Patches): the plane is tiled by square cells of side `patch_size` in the
  // in-plane frame (center; u = normal.unitOrthogonal(), v = normal x u); cell (i, j) holds one square
  // patch of side sqrt(persistence) * patch_size at a position drawn from `patch_seed`, i and j.
  double persistence = 1.0;  ///< [-]
  double patch_size = 0.0;   ///< [m]
  std::uint64_t patch_seed = 0;
};

struct CutStatistics {
  double intact_volume = 0.0;     ///< volume of the intact region before cutting [m^3]
  double excavated_volume = 0.0;  ///< volume removed by excavations [m^3]
  /// Cuts skipped because they would have made a sliver (SliverAction::Uncut): the sliver stays
  /// merged with the block it would have been cut from.
  int slivers_merged = 0;
  /// Blocks in the model below the sliver thresholds (kept with SliverAction::Report, or made by an
  /// excavation, which must not be skipped).
  int slivers_reported = 0;
  std::vector<int> sliver_blocks;  ///< indices into Model::blocks of the reported slivers
  int cuts = 0;                    ///< successful block splits
  double volume_total = 0.0;       ///< sum of block volumes [m^3]
  double volume_min = 0.0;         ///< [m^3]
  double volume_max = 0.0;         ///< [m^3]
  long faces_total = 0;            ///< sum over blocks of their face counts
  double cut_seconds = 0.0;        ///< wall time of cut() [s]
};

struct Model {
  std::vector<Polyhedron> blocks;
  std::vector<Fracture> fractures;
  double tolerance = 1e-9;  ///< geometric tolerance used by the cutter [m]
  CutStatistics stats;
};

/// Fraction of the planar convex polygon `face` (lying in the plane of `f`) that is open fracture
/// according to the shape of `f` [-]. 1 for a persistent fracture.
double fracture_fraction(const Fracture& f, const std::vector<Vec3>& face);

/// The open patches of a Patches fracture `f` inside the planar convex polygon `region` (in the plane
/// of `f`), each clipped to `region`, in cell order. Empty for other shapes.
std::vector<std::vector<Vec3>> patch_squares(const Fracture& f, const std::vector<Vec3>& region);

}  // namespace talus::blocks
