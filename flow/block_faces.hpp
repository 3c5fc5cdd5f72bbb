#pragma once
/// Where the flow elements of a cut model lie on its blocks. The network of a cut model is the set of fracture
/// faces between blocks, each on the open part of its fracture: the cutter cuts every block a fracture meets
/// through, so that set is the fracture's network piece (flow/network.hpp), and the network is built from the
/// model's fractures. This header finds, for every element, the joints beneath it: the overlaps of a face of the
/// block below a fracture with a face of the block above it (face pairs), and the share of the element on each
/// (docs/flow.md, "Coupling"). Geometry only, built once; the mechanics' state of each pair changes between
/// stress states, the map does not.
///
///   const flow::FaceMap map = flow::build_face_map(model, network, disc);
///   for (int k = map.begin[e]; k < map.begin[e + 1]; ++k) use(map.pairs[map.pair[k]], map.weight[k]);
#include <cstdint>
#include <vector>

#include "blocks/model.hpp"
#include "flow/discretisation.hpp"
#include "flow/network.hpp"

namespace talus::flow {

/// One joint of a cut model: where a face of the block below a fracture overlaps a face of the block above it.
/// Two convex blocks touch in at most one plane, so a pair of blocks has at most one FacePair.
struct FacePair {
  FractureId fracture = -1;
  BodyId lower = -1;                     ///< the block whose face has its outward normal along the fracture normal
  BodyId upper = -1;                     ///< the block on the other side
  int lower_face = -1, upper_face = -1;  ///< face indices in those blocks
  std::vector<Vec3> polygon;             ///< the overlap, counter-clockwise about `normal` [m]
  double area = 0.0;                     ///< [m^2]
  double open_area = 0.0;                ///< area of the overlap on the fracture's open part (its network pieces) [m^2]
  Vec3 centroid = Vec3::Zero();          ///< [m]
  Vec3 normal = Vec3::UnitZ();           ///< the fracture's unit normal, from `lower` to `upper` [-]
};

/// The face pairs of a model and, per element of a discretisation, the pairs it lies on.
struct FaceMap {
  std::vector<FacePair> pairs;
  /// Element e lies on pairs pair[k] with weight[k] for k in [begin[e], begin[e + 1]).
  std::vector<std::int32_t> begin;
  std::vector<std::int32_t> pair;
  /// Area of the element's overlap with the pair for triangles [m^2]; length of the pipe inside it [m].
  std::vector<double> weight;
  std::vector<double> extent;  ///< per element: its area [m^2] (triangle) or length [m] (pipe)
  /// Elements with more than 1e-6 of their extent on no pair (a cut the cutter skipped as a sliver leaves a
  /// fracture inside a block), their summed extent off the pairs, and their source fracture ids.
  long unmatched = 0;
  double unmatched_extent = 0.0;
  std::vector<FractureId> unmatched_fractures;
};

/// The face pairs of `model` (faces tagged with a fracture id, paired across their fracture) and the map of every
/// element of `d` (a discretisation of `net`, built from model.fractures) onto them. Overlaps below 1e-9 of the
/// smaller face's area (faces that only share an edge) are not pairs.
FaceMap build_face_map(const blocks::Model& model, const Network& net, const Discretisation& d);

/// The part of the convex polygon `poly` inside the convex polygon `clip`, both planar in one plane and
/// counter-clockwise about `normal` (Sutherland-Hodgman) [m].
std::vector<Vec3> clip_convex(const std::vector<Vec3>& poly, const std::vector<Vec3>& clip, const Vec3& normal);

}  // namespace talus::flow
