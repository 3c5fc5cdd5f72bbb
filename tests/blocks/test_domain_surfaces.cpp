// The named faces of the intact volume (blocks/domain_surfaces.hpp): every face of a box, of a slope with
// a toe and of a tunnel is named by the plane it lies on.
#include <gtest/gtest.h>

#include <map>

#include "blocks/cutter.hpp"
#include "blocks/domain_surfaces.hpp"

namespace talus::blocks {
namespace {

std::map<std::string, int> faces_per_surface(const ModelSettings& s) {
  const Model m = cut(s, 1);
  const DomainSurfaces surfaces(s.domain, m.tolerance);
  std::map<std::string, int> count;
  for (const Polyhedron& b : m.blocks)
    for (const Face& f : b.faces())
      if (const std::optional<DomainSurface> k = surfaces.of(f)) ++count[surface_name(*k)];
  return count;
}

}  // namespace

TEST(DomainSurfaces, BoxFacesAreNamedByAxis) {
  ModelSettings s;
  s.domain.max = Vec3(2, 3, 4);
  const std::map<std::string, int> c = faces_per_surface(s);
  const std::map<std::string, int> expected = {{"base", 1}, {"top", 1},   {"west", 1},
                                               {"east", 1}, {"south", 1}, {"north", 1}};
  EXPECT_EQ(c, expected);
}

// A 70-degree slope face (its outward normal has z = cos 70 = 0.34: the rule "fixed when z < 0.5" held it)
// with a toe floor: slope face, upper face (dip 0 at z = max: named upper face, not top), toe and the box
// faces that remain (the east face is cut away by the slope face down to the toe).
TEST(DomainSurfaces, SlopeFacesAreNamedByTheirPlanes) {
  ModelSettings s;
  s.domain.type = "slope";
  s.domain.max = Vec3(30, 10, 20);
  s.domain.face_dip = 70.0;
  s.domain.face_dip_direction = 90.0;
  s.domain.face_point = Vec3(20, 5, 10);
  s.domain.upper_point = Vec3(15, 5, 20);
  s.domain.toe_elevation = 5.0;
  const std::map<std::string, int> c = faces_per_surface(s);
  EXPECT_EQ(c.count("top"), 0u);
  for (const char* name : {"base", "west", "east", "south", "north", "slope_face", "upper_face", "toe"})
    EXPECT_GE(c.count(name), 1u) << name;
  EXPECT_EQ(parse_surface("slope_face"), DomainSurface::SlopeFace);
  EXPECT_FALSE(parse_surface("slope").has_value());
}

TEST(DomainSurfaces, TunnelFacesAreExcavation) {
  ModelSettings s;
  s.domain.type = "tunnel";
  s.domain.max = Vec3(20, 20, 20);
  TunnelSettings t;
  t.center = Vec3(10, 10, 10);
  t.radius = 3.0;
  s.domain.tunnel = t;
  const std::map<std::string, int> c = faces_per_surface(s);
  EXPECT_GE(c.at("excavation"), 16);  // one face per side of the 16-gon (split between the blocks)
  EXPECT_EQ(c.count("surface"), 0u);
}

}  // namespace talus::blocks
