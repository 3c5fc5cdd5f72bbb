// Graph (pipe) discretisation: nodes at trace midpoints, pipes between the nodes of each fracture.
#include <algorithm>

#include "flow/discretisation.hpp"

namespace talus::flow {

Discretisation build_graph(const Network& net, std::uint8_t bc_faces, GraphEdges edges) {
  Discretisation d;
  d.method = Method::Graph;
  d.nodes_per_element = 2;
  d.min_angle_deg = 0.0;
  for (const NetworkFracture& f : net.fractures) d.fracture_source.push_back(f.source);
  std::vector<int> node_of(net.traces.size(), -1);
  for (std::size_t t = 0; t < net.traces.size(); ++t) {
    const Trace& tr = net.traces[t];
    if (tr.b < 0 && !(bc_faces >> tr.face & 1)) continue;  // a no-flow face carries no node
    node_of[t] = int(d.nodes());
    const Vec3 m = tr.midpoint();
    d.node_xyz.insert(d.node_xyz.end(), {m.x(), m.y(), m.z()});
    d.node_faces.push_back(tr.b < 0 ? std::uint8_t(1u << tr.face) : std::uint8_t(0));
  }
  std::vector<int> tr;
  std::vector<Eigen::Vector2d> pts;
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t f = 0; f < net.fractures.size(); ++f) {
    const NetworkFracture& fr = net.fractures[f];
    tr.clear();
    for (int t : fr.traces)
      if (node_of[t] >= 0) tr.push_back(t);
    pairs.clear();
    if (edges == GraphEdges::Complete || tr.size() <= 3) {
      for (int a = 0; a < int(tr.size()); ++a)
        for (int b = a + 1; b < int(tr.size()); ++b) pairs.emplace_back(a, b);
    } else {
      pts.clear();
      for (int t : tr) {
        const Vec3 m = net.traces[t].midpoint() - fr.origin;
        pts.emplace_back(fr.u.dot(m), fr.v.dot(m));
      }
      pairs = delaunay_edges(pts);
    }
    for (auto [a, b] : pairs) {
      const int i = node_of[tr[a]], j = node_of[tr[b]];
      const double L = (d.node(i) - d.node(j)).norm();
      const double w = std::min(net.traces[tr[a]].length(), net.traces[tr[b]].length());
      if (!(L > net.tolerance)) {  // coincident midpoints: the two traces meet the same place
        ++d.degenerate_elements;
        continue;
      }
      const int e = int(d.elements());
      d.element_nodes.insert(d.element_nodes.end(), {i, j});
      d.element_fracture.push_back(int(f));
      d.element_size.push_back(w);
      d.ci.push_back(i), d.cj.push_back(j), d.ce.push_back(e), d.cg.push_back(w / L);
    }
  }
  return d;
}

}  // namespace talus::flow
