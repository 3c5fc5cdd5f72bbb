#pragma once
/// Narrow phase: one dispatch table by shape pair, method selection for polyhedron pairs, counters
/// (contact/narrow_phase.cpp). The routines of the table live by method: the common-plane search
/// (common_plane.cpp, its AVX2 kernels in common_plane_avx2.cpp), the manifold and sub-contact builder
/// (manifold_builder.cpp), the GJK/EPA method with its fallback (gjk.cpp), the exact reference
/// (exact_reference.cpp) and the rows with a sphere (sphere_rows.cpp).
///
///   NarrowPhase np(settings.narrow);
///   Manifold m;
///   if (np.detect(a, world_shape[a], b, world_shape[b], m)) ... // m.normal points from a to b
#include <array>
#include <cstdint>
#include <vector>

#include "contact/manifold.hpp"
#include "contact/settings.hpp"
#include "contact/shape.hpp"

namespace talus::contact {

/// What the narrow phase did; reported in summary.json (docs/summary/contact.md).
struct NarrowPhaseCounters {
  std::uint64_t pairs_tested = 0;  ///< detect() calls
  std::uint64_t contacts = 0;      ///< calls that returned a contact
  std::uint64_t fallbacks = 0;     ///< GJK result rejected (failed / ambiguous) and replaced by common plane
  std::uint64_t failures = 0;      ///< no method produced a valid result (pair reported as no contact)
  std::array<std::uint64_t, kContactTypeCount> by_type{};  ///< contacts per ContactType
  void add(const NarrowPhaseCounters& o);
};

/// Thread safety: scratch space is thread-local, so one NarrowPhase per thread may run concurrently;
/// merge their counters with NarrowPhaseCounters::add.
class NarrowPhase {
 public:
  explicit NarrowPhase(NarrowPhaseSettings settings = {});

  /// Contact between two posed (world-space) shapes of bodies a and b. Returns true and fills `out`
  /// (normal from a to b) when their gap is at most interaction_range; otherwise false. Never throws
  /// for any geometry; non-finite input is counted as a failure and returns false.
  bool detect(BodyId a, const Shape& shape_a, BodyId b, const Shape& shape_b, Manifold& out);

  const NarrowPhaseSettings& settings() const { return settings_; }
  void set_simd_lanes(int lanes) { settings_.simd_lanes = lanes; }
  const NarrowPhaseCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = {}; }

 private:
  NarrowPhaseSettings settings_;
  NarrowPhaseCounters counters_;
};

// Individual routines of the dispatch table (normal from the first to the second shape). Each returns
// false when the gap exceeds `range`. Exposed for tests and benchmarks.
bool polyhedron_polyhedron_common_plane(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                                        const NarrowPhaseSettings& s, Manifold& out);
/// libccd GJK/EPA/MPR on range-inflated supports. Returns 1 = contact, 0 = no contact, -1 = failed or
/// ambiguous (caller falls back).
int polyhedron_polyhedron_gjk(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const NarrowPhaseSettings& s,
                              Manifold& out);
/// Exact reference (contact/exact_reference.cpp): normal and gap from the exact hull of the Minkowski
/// difference, then the same feature classification and clipping as build_manifold(). ~1 ms per pair.
bool polyhedron_polyhedron_exact(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const NarrowPhaseSettings& s,
                                 Manifold& out);
/// Contact of a and b given the common-plane normal (from a to b) and gap found by any method: classifies
/// the touching features, clips faces into the contact polygon and fills the sub-contacts.
void build_manifold(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Vec3& normal, double gap,
                    const NarrowPhaseSettings& s, Manifold& out);
/// Area weights of the vertices of a convex polygon (counter-clockwise, in its plane) [m^2] into `weights`;
/// returns the area (0 for fewer than three vertices). With c the area centroid and A_i the area of the
/// triangle (c, v_i, v_i+1), vertex i gets (A_i-1 + A_i) / 2: the weights sum to the area and their first
/// moment is area x c, so a uniform pressure lumped at the vertices has its exact resultant and moment and
/// a linearly varying one its exact resultant. Unlike a fan from one vertex (which has the same two sums),
/// the weights do not depend on which vertex comes first, and a vertex that splits in two within the
/// clipping tolerance shares its weight between the two: the weights change continuously with the polygon
/// (docs/contact.md, "Area weights").
double vertex_area_weights(const std::vector<Eigen::Vector2d>& polygon, std::vector<double>& weights);
bool sphere_sphere(const Sphere& a, const Sphere& b, double range, Manifold& out);
bool sphere_polyhedron(const Sphere& a, const ConvexPolyhedron& b, double range, Manifold& out);
bool halfspace_polyhedron(const HalfSpace& a, const ConvexPolyhedron& b, const NarrowPhaseSettings& s, Manifold& out);
bool halfspace_sphere(const HalfSpace& a, const Sphere& b, double range, Manifold& out);

}  // namespace talus::contact
