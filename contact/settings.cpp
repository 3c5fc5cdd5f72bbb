#include "contact/settings.hpp"

#include "contact/manifold.hpp"

namespace talus::contact {

const char* to_string(Method m) {
  switch (m) {
    case Method::CommonPlane: return "common_plane";
    case Method::Gjk: return "gjk";
    case Method::Exact: return "exact";
  }
  return "?";
}
const char* to_string(FallbackPolicy p) { return p == FallbackPolicy::CommonPlane ? "common_plane" : "none"; }
const char* to_string(BroadPhaseKind k) {
  switch (k) {
    case BroadPhaseKind::CellGrid: return "cell_grid";
    case BroadPhaseKind::DynamicAabbTree: return "aabb_tree";
    case BroadPhaseKind::BruteForce: return "brute_force";
  }
  return "?";
}
bool parse_method(const std::string& w, Method& out) {
  for (Method m : {Method::CommonPlane, Method::Gjk, Method::Exact})
    if (w == to_string(m)) {
      out = m;
      return true;
    }
  return false;
}
bool parse_fallback(const std::string& w, FallbackPolicy& out) {
  for (FallbackPolicy p : {FallbackPolicy::CommonPlane, FallbackPolicy::None})
    if (w == to_string(p)) {
      out = p;
      return true;
    }
  return false;
}
bool parse_broad_phase(const std::string& w, BroadPhaseKind& out) {
  for (BroadPhaseKind k : {BroadPhaseKind::CellGrid, BroadPhaseKind::DynamicAabbTree, BroadPhaseKind::BruteForce})
    if (w == to_string(k)) {
      out = k;
      return true;
    }
  return false;
}

const char* to_string(ContactType t) {
  static const char* names[kContactTypeCount] = {"none",        "vertex_face", "edge_edge",     "edge_face",
                                                 "face_face",   "vertex_edge", "vertex_vertex", "sphere_sphere",
                                                 "sphere_face", "sphere_edge", "sphere_vertex"};
  const int i = int(t);
  return i >= 0 && i < kContactTypeCount ? names[i] : "?";
}

}  // namespace talus::contact
