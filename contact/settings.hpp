#pragma once
/// Contact detection settings ([contact] section of a case). Plain data; see docs/cases/contact.md.
#include <string>

namespace talus::contact {

/// Narrow-phase method for polyhedron pairs.
enum class Method : int {
  CommonPlane = 0,  ///< separating-axis common plane with feature classification (default)
  Gjk = 1,          ///< libccd MPR/GJK-EPA penetration on range-inflated supports, checked; falls back
  Exact = 2,        ///< exact reference (CGAL hull of the Minkowski difference); slow, for tests
};
enum class FallbackPolicy : int {
  CommonPlane = 0,  ///< when Gjk fails or is ambiguous, use the common-plane result (counted)
  None = 1,         ///< report the pair as a failure (counted) and return no contact
};
enum class BroadPhaseKind : int { CellGrid = 0, DynamicAabbTree = 1, BruteForce = 2 };

struct NarrowPhaseSettings {
  Method method = Method::CommonPlane;
  /// Pairs whose gap exceeds this produce no contact [m]. 0 = touching or overlapping only.
  double interaction_range = 0.0;
  /// Two faces whose normals are antiparallel within this angle form a face-face (or edge-face) contact;
  /// an edge within it of the common plane lies "on" the plane [deg].
  double face_angle_tolerance = 0.5;
  FallbackPolicy fallback = FallbackPolicy::CommonPlane;
  /// Track Manifold::normal_margin in the common-plane search (the engine turns it on with a geometry
  /// update distance > 0, the only user). Off, polyhedron pairs report margin 0 and the search skips
  /// the runner-up bookkeeping (a comparison per axis and a square root per edge axis that beats it).
  bool track_normal_margin = false;
  /// The SIMD setting (core/simd/dispatch.hpp; the engine sets it from World::simd_lanes): with 0 or 4 the
  /// Gauss-map test of the common-plane search runs four edge pairs at a time with AVX2 where the CPU has it
  /// (shapes of at most 8 faces), else the scalar test. The result is bitwise the same either way.
  int simd_lanes = 0;
};

struct BroadPhaseSettings {
  BroadPhaseKind kind = BroadPhaseKind::CellGrid;
  /// Verlet skin: AABBs are inflated by this on every side; the pair list is rebuilt only when some
  /// body's bounds leave its inflated box [m].
  double skin = 0.0;
  /// Same as NarrowPhaseSettings::interaction_range: pairs within this distance are reported [m].
  double interaction_range = 0.0;
};

struct ContactSettings {
  NarrowPhaseSettings narrow;
  BroadPhaseSettings broad;
};

/// Case-file spellings: "common_plane" | "gjk" | "exact"; "common_plane" | "none";
/// "cell_grid" | "aabb_tree" | "brute_force". parse_* return false on an unknown word.
const char* to_string(Method m);
const char* to_string(FallbackPolicy p);
const char* to_string(BroadPhaseKind k);
bool parse_method(const std::string& word, Method& out);
bool parse_fallback(const std::string& word, FallbackPolicy& out);
bool parse_broad_phase(const std::string& word, BroadPhaseKind& out);

}  // namespace talus::contact
