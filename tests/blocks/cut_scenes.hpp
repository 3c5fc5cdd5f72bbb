#pragma once
// Scenes for the cut on ranks (tests/blocks/test_cut_ranks.cpp, tests/mpi/test_mpi_cut.cpp): every step
// of the cutter (joint sets, DFN rounds, persistence patches, explicit discs, tunnel excavation with
// sliver merging or reporting, slope with a toe, non-convex prism), and a bitwise comparison of models.
#include <cmath>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "blocks/model.hpp"
#include "blocks/settings.hpp"

namespace talus::blocks::test {

struct CutScene {
  std::string name;
  ModelSettings settings;
  std::uint64_t seed = 1;
};

inline JointSetSettings scene_joint_set(double dip, double dd, double spacing, Vec3 origin) {
  JointSetSettings j;
  j.dip = dip, j.dip_direction = dd, j.spacing = spacing, j.origin = origin;
  return j;
}

inline DfnSettings scene_dfn(double p32, double rmin, double rmax) {
  DfnSettings d;
  d.p32 = p32, d.radius_min = rmin, d.radius_max = rmax;
  return d;
}

inline std::vector<CutScene> cut_scenes() {
  std::vector<CutScene> v;
  {  // 0: three persistent orthogonal sets, 11 x 11 x 6 blocks
    CutScene c{"three sets", {}, 1};
    c.settings.domain.max = Vec3(10, 10, 10);
    c.settings.joint_sets = {scene_joint_set(90, 90, 1, Vec3::Constant(0.5)),
                             scene_joint_set(90, 0, 1, Vec3::Constant(0.5)),
                             scene_joint_set(0, 0, 2, Vec3::Constant(0.5))};
    v.push_back(c);
  }
  {  // 1: a DFN alone in a box (shared out inside the fracture rounds)
    CutScene c{"dfn", {}, 3};
    c.settings.domain.max = Vec3(20, 15, 10);
    c.settings.dfn = {scene_dfn(0.4, 1.0, 8.0)};
    v.push_back(c);
  }
  {  // 2: a scattered set and a DFN, sliver rule on (uncut)
    CutScene c{"set and dfn", {}, 2};
    c.settings.domain.max = Vec3(20, 15, 10);
    JointSetSettings j = scene_joint_set(60, 30, 3.0, Vec3::Zero());
    j.fisher_k = 50;
    c.settings.joint_sets = {j};
    c.settings.dfn = {scene_dfn(0.3, 1.0, 8.0)};
    c.settings.cut.min_volume = 1e-4;
    v.push_back(c);
  }
  {  // 3: persistence patches and an explicit disc and polygon
    CutScene c{"patches and explicit", {}, 7};
    c.settings.domain.max = Vec3(10, 10, 10);
    JointSetSettings j = scene_joint_set(80, 10, 1.5, Vec3::Zero());
    j.persistence = 0.6;
    c.settings.joint_sets = {j, scene_joint_set(20, 200, 2.0, Vec3(0.1, 0.2, 0.3))};
    FractureSettings disc;
    disc.center = Vec3(5, 5, 5), disc.radius = 3, disc.dip = 45, disc.dip_direction = 120;
    FractureSettings poly;
    poly.polygon = {Vec3(1, 1, 3), Vec3(8, 1, 3.5), Vec3(8, 8, 4), Vec3(1, 8, 3.5)};
    c.settings.fractures = {disc, poly};
    v.push_back(c);
  }
  for (SliverAction a : {SliverAction::Uncut, SliverAction::Report}) {  // 4, 5: horseshoe tunnel, set + DFN
    CutScene c{a == SliverAction::Uncut ? "tunnel, slivers merged" : "tunnel, slivers reported", {}, 7};
    c.settings.domain.type = "tunnel";
    c.settings.domain.max = Vec3(24, 10, 24);
    TunnelSettings t;
    t.shape = TunnelShape::Horseshoe;
    t.center = Vec3(12, 5, 12), t.radius = 3.0, t.height = 2.5;
    c.settings.domain.tunnel = t;
    JointSetSettings j = scene_joint_set(70, 120, 2.0, Vec3::Zero());
    j.persistence = 0.8;
    j.fisher_k = 40;
    c.settings.joint_sets = {j};
    c.settings.dfn = {scene_dfn(0.05, 1.0, 8.0)};
    c.settings.cut.sliver_action = a;
    v.push_back(c);
  }
  {  // 6: slope with a toe, one set
    CutScene c{"slope with toe", {}, 1};
    c.settings.domain.type = "slope";
    c.settings.domain.max = Vec3(100, 10, 50);
    c.settings.domain.face_dip = 45, c.settings.domain.face_dip_direction = 90;
    c.settings.domain.face_point = Vec3(50, 0, 0), c.settings.domain.upper_point = Vec3(0, 0, 40);
    c.settings.domain.toe_elevation = 10;
    c.settings.joint_sets = {scene_joint_set(90, 90, 7.0, Vec3(1, 0, 0)), scene_joint_set(30, 270, 6.0, Vec3::Zero())};
    v.push_back(c);
  }
  {  // 7: non-convex prism, DFN
    CutScene c{"prism", {}, 5};
    c.settings.domain.type = "prism";
    c.settings.domain.section = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 0, 4),
                                 Vec3(4, 0, 4), Vec3(4, 0, 10), Vec3(0, 0, 10)};
    c.settings.domain.extrusion = Vec3(0, 5, 0);
    c.settings.dfn = {scene_dfn(0.5, 0.5, 4.0)};
    v.push_back(c);
  }
  return v;
}

/// "" when `a` and `b` are bitwise the same model (blocks in order, vertices, faces and their attributes,
/// statistics); otherwise the first difference.
inline std::string first_difference(const Model& a, const Model& b) {
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  if (a.blocks.size() != b.blocks.size())
    return "blocks " + std::to_string(a.blocks.size()) + " != " + std::to_string(b.blocks.size());
  for (std::size_t i = 0; i < a.blocks.size(); ++i) {
    const Polyhedron &p = a.blocks[i], &q = b.blocks[i];
    const std::string at = "block " + std::to_string(i) + ": ";
    if (p.vertices().size() != q.vertices().size() || p.faces().size() != q.faces().size()) return at + "sizes";
    for (std::size_t k = 0; k < p.vertices().size(); ++k)
      for (int c = 0; c < 3; ++c)
        if (!same(p.vertices()[k][c], q.vertices()[k][c])) return at + "vertex " + std::to_string(k);
    for (std::size_t f = 0; f < p.faces().size(); ++f) {
      const Face &x = p.faces()[f], &y = q.faces()[f];
      if (x.loop != y.loop || x.origin != y.origin || x.fracture != y.fracture ||
          !same(x.fracture_fraction, y.fracture_fraction) || !same(x.plane.offset, y.plane.offset) ||
          !same(x.plane.normal.x(), y.plane.normal.x()) || !same(x.plane.normal.y(), y.plane.normal.y()) ||
          !same(x.plane.normal.z(), y.plane.normal.z()))
        return at + "face " + std::to_string(f);
    }
  }
  const CutStatistics &s = a.stats, &t = b.stats;
  if (s.cuts != t.cuts) return "cuts " + std::to_string(s.cuts) + " != " + std::to_string(t.cuts);
  if (s.slivers_merged != t.slivers_merged)
    return "slivers_merged " + std::to_string(s.slivers_merged) + " != " + std::to_string(t.slivers_merged);
  if (s.sliver_blocks != t.sliver_blocks) return "sliver_blocks";
  if (s.faces_total != t.faces_total) return "faces_total";
  for (auto [x, y, name] :
       {std::tuple{s.intact_volume, t.intact_volume, "intact_volume"},
        std::tuple{s.excavated_volume, t.excavated_volume, "excavated_volume"},
        std::tuple{s.volume_total, t.volume_total, "volume_total"},
        std::tuple{s.volume_min, t.volume_min, "volume_min"}, std::tuple{s.volume_max, t.volume_max, "volume_max"}})
    if (!same(x, y)) return std::string(name) + " differs";
  if (a.fractures.size() != b.fractures.size()) return "fractures";
  return "";
}

}  // namespace talus::blocks::test
