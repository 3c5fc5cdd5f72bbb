#pragma once
/// Result of the narrow phase for one pair of bodies: common plane, contact type, contact polygon and
/// sub-contacts with area weights and stable feature ids.
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace talus::contact {

/// Which features of body a and body b touch (a's feature first).
enum class ContactType : std::uint8_t {
  None = 0,
  VertexFace,    ///< vertex of a on face of b, or face of a against vertex of b
  EdgeEdge,      ///< two non-parallel edges crossing
  EdgeFace,      ///< edge lying on a face (line contact; two end sub-contacts)
  FaceFace,      ///< two (nearly) coplanar faces: contact polygon with area
  VertexEdge,    ///< vertex against an edge (either order)
  VertexVertex,  ///< two vertices
  SphereSphere,
  SphereFace,  ///< sphere against a polyhedron face or a half-space
  SphereEdge,
  SphereVertex,
};
const char* to_string(ContactType t);
inline constexpr int kContactTypeCount = 11;

/// Kind of a polyhedron feature in a feature id.
enum class FeatureKind : std::uint32_t { None = 0, Vertex = 1, Edge = 2, Face = 3 };

/// Stable 64-bit id of a sub-contact: the feature of a (high 32 bits) and the feature of b (low 32 bits),
/// each as (kind << 30 | index). Unchanged while the same two features touch, whatever the step or the
/// order in which pairs were found.
inline std::uint64_t feature_id(FeatureKind ka, int ia, FeatureKind kb, int ib) {
  const auto half = [](FeatureKind k, int i) {
    return (std::uint64_t(k) << 30) | (std::uint64_t(std::uint32_t(i)) & 0x3fffffffu);
  };
  return (half(ka, ia) << 32) | half(kb, ib);
}
/// The same pair seen with a and b exchanged.
inline std::uint64_t swap_feature_id(std::uint64_t id) { return (id << 32) | (id >> 32); }

struct SubContact {
  Vec3 point = Vec3::Zero();  ///< world point, midway between the two surfaces [m]
  double area = 0.0;          ///< area weight [m^2]; 0 for point-like contacts
  double gap = 0.0;           ///< gap along the normal at this point, negative = overlap [m]
  std::uint64_t feature = 0;  ///< stable id of the generating feature pair (see feature_id)
};

struct Manifold {
  BodyId a = -1, b = -1;
  Vec3 normal = Vec3::UnitZ();  ///< unit normal of the common plane, pointing from a to b [-]
  ContactType type = ContactType::None;
  double gap = 0.0;  ///< smallest gap, negative = overlap (penetration depth) [m]
  /// Contact polygon in the common plane for FaceFace (area > 0) and the two-point segment for EdgeFace,
  /// counter-clockwise seen from b looking towards a (i.e. about +normal) [m].
  std::vector<Vec3> polygon;
  double area = 0.0;  ///< polygon area = sum of sub-contact area weights [m^2]
  std::vector<SubContact> points;
  bool fallback = false;  ///< produced by the fallback method (see NarrowPhaseCounters)
  /// The sub-contacts come from two (nearly) coplanar faces: their area weights are the whole of their area,
  /// and vanish with the polygon when it degenerates to a segment or a point (faces side by side). False for
  /// point-like contacts by nature (a vertex, an edge or a ridge against a face, two crossing edges), which
  /// have no area weight and get an equivalent area (docs/joints.md, "Point-like contacts").
  bool coplanar = false;
  /// How decisive the normal is [m]: the separation of the chosen axis minus the largest separation of
  /// an axis with another normal (beyond the face angle tolerance). The two bodies must move relative to
  /// each other by at least normal_margin / 2 (largest displacement of a point of one body in the frame
  /// of the other) before another normal could be chosen. 0 for a tie (blocks cut from one volume
  /// touching along an edge or at a corner) and when unknown (GJK, exact reference, or common plane without
  /// NarrowPhaseSettings::track_normal_margin); infinity where the
  /// normal cannot jump (sphere and half-space contacts).
  double normal_margin = 0.0;
  void clear() {
    polygon.clear(), points.clear();
    type = ContactType::None, area = 0, gap = 0, fallback = false, coplanar = false, normal_margin = 0;
  }
};

}  // namespace talus::contact
