#pragma once
/// A discretisation of steady Darcy flow on a fracture network, in one form shared by the conforming mesh
/// and the graph: head unknowns at nodes, elements (triangles or pipes) each belonging to one fracture,
/// and couplings (i, j, g, element). The system matrix is
///   A = sum_c T(element_c) g_c (e_i - e_j)(e_i - e_j)^T,
/// with T the element's transmissivity [m^2/s] and g a geometric factor [-]: the P1 (= control-volume
/// finite element) edge weight cot(opposite angle) / 2 of each triangle edge, or width / length of a
/// pipe. The flow from node i to node j is q = T g (h_i - h_j) [m^3/s]. Geometry only: apertures enter
/// through T at assembly (flow/system.hpp), so one discretisation serves any number of aperture fields.
/// Arrays are contiguous, one value (or a fixed number) per item, for numpy views.
#include <cstdint>
#include <vector>

#include "flow/network.hpp"

namespace talus::flow {

enum class Method { Mesh, Graph };

struct Discretisation {
  Method method = Method::Mesh;
  int nodes_per_element = 3;                   ///< 3 (triangles) or 2 (pipes)
  std::vector<double> node_xyz;                ///< 3 per node [m]
  std::vector<std::uint8_t> node_faces;        ///< per node: BoxFace bits of the domain faces it lies on
  std::vector<std::int32_t> element_nodes;     ///< nodes_per_element per element
  std::vector<std::int32_t> element_fracture;  ///< network fracture index per element
  std::vector<double> element_size;            ///< triangle area [m^2] or pipe width [m]
  std::vector<FractureId> fracture_source;     ///< per network fracture: its source fracture id (for messages)
  // couplings
  std::vector<std::int32_t> ci, cj, ce;  ///< node i, node j, element
  std::vector<double> cg;                ///< geometric factor g [-]
  // quality (mesh)
  double min_angle_deg = 60.0;  ///< smallest triangle angle [deg]
  int min_angle_fracture = -1;  ///< network fracture of that triangle
  int steiner_nodes = 0;        ///< vertices the triangulator added at crossing constraints (not shared)
  int degenerate_elements = 0;  ///< triangles of (near) zero area skipped
  double target_size = 0.0;     ///< element size asked for [m]

  std::size_t nodes() const { return node_faces.size(); }
  std::size_t elements() const { return element_fracture.size(); }
  std::size_t couplings() const { return ci.size(); }
  Vec3 node(std::size_t i) const { return Vec3(node_xyz[3 * i], node_xyz[3 * i + 1], node_xyz[3 * i + 2]); }
};

/// Conforming triangulation of every fracture (CGAL 2D constrained Delaunay, flow/mesh_cgal.cpp): each
/// trace is split at the same points for both of its fractures, so traces are shared edges and the head
/// is continuous across intersections. `size`: target edge length [m].
Discretisation build_mesh(const Network& net, double size);

/// Pipes of the graph model on each fracture: between neighbours of the 2D Delaunay triangulation of
/// its nodes (at most 3 k - 6 for k nodes), or between every pair (k (k - 1) / 2, dfnGraph's
/// intersection graph).
enum class GraphEdges { Delaunay, Complete };

/// Graph (pipe) model: one node per intersection trace and per boundary trace on a face in `bc_faces`,
/// located at its midpoint; on each fracture pipes between its nodes (`edges`) with
/// g = min(l_i, l_j) / |x_i - x_j| (l: trace lengths). Nodes with coincident midpoints share no pipe.
Discretisation build_graph(const Network& net, std::uint8_t bc_faces, GraphEdges edges = GraphEdges::Delaunay);

/// Edges (i < j, sorted) of the 2D Delaunay triangulation of `points` (CGAL, flow/mesh_cgal.cpp);
/// for collinear points the chain of neighbours. Coincident points: one of them takes part.
std::vector<std::pair<int, int>> delaunay_edges(const std::vector<Eigen::Vector2d>& points);

}  // namespace talus::flow
