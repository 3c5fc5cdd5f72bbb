#pragma once
/// Maximum key blocks of a slope (as SWedge and the Hoek & Bray planar slide define them) and of a
/// tunnel (as Unwedge defines them): for every removable joint pyramid the largest block the free
/// surfaces and the size limit allow, built as convex polyhedra from half-spaces, with its loads, mode
/// and factor of safety. See docs/keyblock.md for the geometry conventions.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "keyblock/block_theory.hpp"
#include "keyblock/geometry.hpp"

namespace talus::keyblock {

/// One maximum key block.
struct KeyBlock {
  std::string free_surface;        ///< "slope", "roof", "floor", "left_wall", "right_wall", "end_ahead", "end_behind"
  std::string code;                ///< joint pyramid code over the analysed planes
  std::vector<ConvexCell> pieces;  ///< convex parts (one, or one per tunnel perimeter face the block touches)
  std::vector<BlockFace> faces;    ///< real faces (joint, free, crack); internal cuts between pieces left out
  double volume = 0.0;             ///< [m^3]
  BlockLoads loads;                ///< weight, water, active force, equilibrium
};

/// The pyramids of the analysed planes on one free surface.
struct SurfacePyramids {
  FreeSurface surface;
  std::vector<Pyramid> pyramids;
};

struct Analysis {
  std::vector<JointPlane> planes;  ///< the planes the codes refer to, in digit order
  std::vector<SurfacePyramids> surfaces;
  std::vector<KeyBlock> blocks;
};

/// Slope geometry. The toe is the origin; the slope face passes through it; the crest is `height`
/// above the toe on the slope face's dip line, and the upper face passes through the crest.
struct SlopeGeometry {
  double face_dip = 60.0, face_dip_direction = 0.0;   ///< [deg]
  double upper_dip = 0.0, upper_dip_direction = 0.0;  ///< [deg]
  double height = 10.0;                               ///< toe to crest [m]
  /// Longest allowed trace of the block on the upper face; 0 = no limit. A longer wedge is scaled down
  /// (smaller height) until its longest upper-face edge equals this [m].
  double max_trace_length = 0.0;
  /// Planes of the slide, as indices into the plane list: one (planar slide) or two (wedge).
  std::vector<int> planes = {0, 1};
  /// Optional basal plane (index, or -1): it passes through the toe and the two wedge planes then meet
  /// along a line through the crest.
  int basal_plane = -1;
  bool tension_crack = false;
  double crack_dip = 90.0, crack_dip_direction = 0.0;  ///< [deg]
  /// Horizontal distance of the crack's trace on the upper face behind the crest, along the slope face's
  /// dip direction [m].
  double crack_distance = 0.0;
  double width = 1.0;  ///< planar slide: width between the two frictionless lateral releases [m]
  /// Hoek & Bray's inputs, used instead of `height` and `crack_distance` when set (analyze_slope converts
  /// them, docs/keyblock.md): H1, the height of the crest above the toe where plane 1 (planes[0]) meets it
  /// [m]; L, the distance of the tension crack's trace from the crest along the trace of plane 1 on the
  /// upper face [m].
  std::optional<double> plane1_height;
  std::optional<double> crack_distance_plane1;
};

/// `g` with Hoek & Bray's plane-1 inputs (plane1_height, crack_distance_plane1) turned into `height` and
/// `crack_distance` for the planes `planes` (the analysed list). Throws InputError when plane 1 does not
/// meet the crest line or the crack's trace, or the crack would lie in front of the crest.
SlopeGeometry with_hoek_bray_inputs(std::span<const JointPlane> planes, SlopeGeometry g);

/// Analyses the slope: pyramids of the slide planes on the free surface "slope" (slope face + upper face)
/// and the maximum block of every removable code. Bolts whose `surface` is empty or "slope" act on it.
/// Throws InputError for inconsistent geometry (an upper face below the toe, a bad plane index).
Analysis analyze_slope(std::span<const JointPlane> planes, const SlopeGeometry& slope, const Loads& loads);

/// Tunnel geometry: a straight prism along the axis with a convex cross-section.
struct TunnelGeometry {
  double trend = 0.0, plunge = 0.0;  ///< axis [deg]
  /// Cross-section vertices (u, v) [m]: u horizontal to the right looking along the axis, v = u x axis
  /// (up for a horizontal tunnel). Convex; either orientation.
  std::vector<Eigen::Vector2d> section;
};

/// Empty when the section is usable, else what is wrong with it.
std::string section_problem(const std::vector<Eigen::Vector2d>& section);

/// Analyses the tunnel: pyramids on the free surfaces "perimeter" (Shi's tunnel theorem), "end_ahead"
/// (the face at the +axis end) and "end_behind"; the maximum perimeter wedge of every removable
/// code (Unwedge's maximum wedge: its projection along the axis circumscribes the section), named by
/// where its base lies (roof, floor, left_wall, right_wall), and the maximum wedge of each end face.
/// Bolts act on the blocks whose free_surface equals their `surface` (or on all if empty).
Analysis analyze_tunnel(std::span<const JointPlane> planes, const TunnelGeometry& tunnel, const Loads& loads);

}  // namespace talus::keyblock
