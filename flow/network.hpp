#pragma once
/// The fracture network of a flow model: every fracture of a model as a convex polygon clipped to the
/// domain box, the fracture-fracture intersection traces, the fracture-boundary traces, connected
/// clusters and the backbone. Geometry and topology only: apertures live elsewhere
/// (flow/aperture.hpp), so a network is built once and re-solved with new apertures. Rules for
/// near-degenerate geometry: docs/flow.md, "Network rules".
///
///   flow::Network net = flow::build_network(fractures, lo, hi, settings.network, bc_face_mask);
#include <cstdint>
#include <string>
#include <vector>

#include "blocks/model.hpp"
#include "flow/settings.hpp"

namespace talus::flow {

/// One planar convex piece of fracture inside the domain (a disc, polygon, persistent plane, or one
/// open patch of a non-persistent joint-set plane).
struct NetworkFracture {
  FractureId source = -1;     ///< id of the blocks::Fracture it comes from (its index in the input list)
  int patch = -1;             ///< patch number of a Patches fracture, else -1
  int joint_set = -1;         ///< joint set of the source fracture, or -1
  std::vector<Vec3> polygon;  ///< vertices, counter-clockwise about `normal` [m]
  Vec3 normal = Vec3::UnitZ();
  Vec3 u = Vec3::UnitX(), v = Vec3::UnitY();  ///< in-plane frame: p = origin + x u + y v
  Vec3 origin = Vec3::Zero();                 ///< [m]
  double area = 0.0;                          ///< [m^2]
  double radius = 0.0;                        ///< disc radius of the source, or sqrt(area / pi) for other shapes [m]
  int cluster = -1;                           ///< index into Network::clusters
  std::vector<int> traces;                    ///< traces on this fracture (indices into Network::traces)
  std::uint8_t faces = 0;                     ///< bit f set: the fracture has a boundary trace on BoxFace f
};

/// A straight trace: where two fractures intersect (b >= 0) or where a fracture meets a domain face
/// (b = -1, face >= 0).
struct Trace {
  int a = -1, b = -1;                       ///< network fracture indices
  int face = -1;                            ///< BoxFace of a boundary trace, else -1
  Vec3 p = Vec3::Zero(), q = Vec3::Zero();  ///< end points [m]
  double length() const { return (q - p).norm(); }
  Vec3 midpoint() const { return 0.5 * (p + q); }
};

struct Cluster {
  std::vector<int> fractures;  ///< network fracture indices
  std::uint8_t faces = 0;      ///< BoxFace bits the cluster touches
};

/// What the builder did, for the summary (`flow.network.*`, docs/summary/flow.md).
struct NetworkStats {
  int input_fractures = 0;               ///< fractures handed in
  int pieces = 0;                        ///< planar pieces inside the domain before removals
  int outside = 0;                       ///< source fractures with no part inside the domain
  int on_boundary = 0;                   ///< pieces lying in a domain face (dropped)
  int coplanar_removed = 0;              ///< pieces removed because they overlap a coplanar piece of lower index
  int short_traces = 0;                  ///< intersections shorter than the tolerance (dropped: no connection)
  int isolated_removed = 0;              ///< pieces in clusters touching no face with a boundary condition
  int dead_ends_removed = 0;             ///< pieces removed by the dead-end rule
  int clusters_all = 0;                  ///< clusters before removals
  std::vector<FractureId> coplanar_ids;  ///< source ids of the removed coplanar pieces
};

struct Network {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Ones();  ///< domain box [m]
  double tolerance = 0.0;                     ///< absolute geometric tolerance [m]
  std::vector<NetworkFracture> fractures;
  std::vector<Trace> traces;
  std::vector<Cluster> clusters;  ///< clusters of the kept fractures
  NetworkStats stats;
  int intersections() const;  ///< traces with b >= 0
};

/// The polygon standing for fracture `f` in its plane (not clipped): an N-gon of the disc's area for a
/// disc, the polygon, a square of side 4 x `extent` for a persistent plane; for Patches, the open
/// squares within `extent` of `near`. Each is counter-clockwise about f.plane.normal.
std::vector<std::vector<Vec3>> fracture_pieces(const blocks::Fracture& f, int disc_sides, const Vec3& near,
                                               double extent);

/// Builds the network of `fractures` inside the box [lo, hi]. `bc_faces`: bit f set when BoxFace f
/// carries a boundary condition (used by remove_isolated / remove_dead_ends). Throws InputError for a
/// degenerate box or settings out of range.
Network build_network(const std::vector<blocks::Fracture>& fractures, const Vec3& lo, const Vec3& hi,
                      const NetworkSettings& settings, std::uint8_t bc_faces);

/// Clusters of `fractures` connected by intersection traces (union-find), each sorted, in order of
/// their smallest member. Exposed for tests.
std::vector<Cluster> find_clusters(const Network& net);

}  // namespace talus::flow
