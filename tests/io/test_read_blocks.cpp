// Case reader of the blocks sections (io/read_blocks.cpp): values, ranges with file:line:key errors,
// CSV import, and a cut of the case read.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "blocks/cutter.hpp"
#include "io/read_sections.hpp"

namespace talus::io {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  // One folder per test process: CTest runs the tests of this file in parallel, and a shared folder let
  // one test read the case.toml another had just written (the flaky ReadBlocks failures).
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("talus_test_read_blocks_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

Case read(const std::string& toml) {
  const std::string path = write_file("case.toml", toml);
  TomlValue doc = parse_toml_file(path);
  CaseTable root = CaseTable::root(doc, path);
  std::vector<CaseTable> sets = root.tables("joint_set");
  Case c;
  c.file = path;
  read_model_sections(root, sets, c);
  for (const CaseTable& s : sets) s.finish();
  root.finish();
  return c;
}

TEST(ReadBlocks, AllSectionsAndDefaults) {
  write_file("discs.csv", "# two discs\ncx,cy,cz,radius,dip,dip_direction\n5,5,5,2,10,20\n1, 2, 3, 0.5, 80, 350\n");
  const Case c = read(R"(
[domain]
type = "tunnel"
min = [0, 0, 0]
max = [20, 10, 20]
[domain.tunnel]
shape = "horseshoe"
radius = 2.5
height = 2.0
sides = 12
center = [10, 5, 10]
[[joint_set]]
dip = 60
dip_direction = 120
spacing = 2.5
spacing_distribution = "lognormal"
persistence = 0.5
fisher_k = 30
friction_angle = 35
cohesion = 1e5
[[fracture]]
csv = "discs.csv"
[[fracture]]
polygon = [[0, 0, 1], [2, 0, 1], [0, 2, 1]]
[dfn]
p32 = 0.1
radius_distribution = "lognormal"
radius_mean = 1.5
radius_sd = 0.5
[cut]
sliver_action = "report"
max_aspect = 200
)");
  const blocks::ModelSettings& m = c.model;
  EXPECT_EQ(m.domain.type, "tunnel");
  ASSERT_TRUE(m.domain.tunnel.has_value());
  EXPECT_EQ(m.domain.tunnel->shape, blocks::TunnelShape::Horseshoe);
  EXPECT_EQ(m.domain.tunnel->sides, 12);
  ASSERT_EQ(m.joint_sets.size(), 1u);
  EXPECT_EQ(m.joint_sets[0].spacing_distribution, blocks::SpacingDistribution::Lognormal);
  EXPECT_EQ(m.joint_sets[0].persistence, 0.5);
  EXPECT_EQ(m.joint_sets[0].strength.friction_angle, 35.0);
  EXPECT_EQ(m.joint_sets[0].strength.cohesion, 1e5);
  EXPECT_FALSE(m.joint_sets[0].strength.normal_stiffness.has_value());
  ASSERT_EQ(m.fractures.size(), 3u);
  EXPECT_EQ(m.fractures[1].center, Vec3(1, 2, 3));
  EXPECT_EQ(m.fractures[1].dip_direction, 350.0);
  EXPECT_EQ(m.fractures[2].polygon.size(), 3u);
  ASSERT_EQ(m.dfn.size(), 1u);
  EXPECT_EQ(m.dfn[0].radius_distribution, blocks::RadiusDistribution::Lognormal);
  EXPECT_EQ(m.cut.sliver_action, blocks::SliverAction::Report);
  EXPECT_EQ(m.cut.max_aspect, 200.0);
  // The case cuts: block volume + excavation = intact box (conservation, 1e-10 relative).
  const blocks::Model model = blocks::cut(m, 1);
  double v = 0;
  for (const auto& b : model.blocks) v += b.volume();
  EXPECT_NEAR(v + model.stats.excavated_volume, 4000.0, 1e-10 * 4000.0);
}

void expect_error(const std::string& toml, const std::string& key, int line) {
  try {
    read(toml);
    FAIL() << "accepted: " << toml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
  }
}

TEST(ReadBlocks, RangeErrorsNameFileLineAndKey) {
  const std::string box = "[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n";
  expect_error(box + "[[joint_set]]\ndip = 10\ndip_direction = 0\nspacing = 0\n", "joint_set[0].spacing", 7);
  expect_error(box + "[[joint_set]]\ndip = 95\ndip_direction = 0\nspacing = 1\n", "joint_set[0].dip", 5);
  expect_error(box + "[[joint_set]]\ndip = 9\ndip_direction = 360\nspacing = 1\n", "joint_set[0].dip_direction", 6);
  expect_error(box + "[[joint_set]]\ndip = 9\ndip_direction = 0\nspacing = 1\npersistence = 0\n",
               "joint_set[0].persistence", 8);
  expect_error(box + "[[joint_set]]\ndip = 9\ndip_direction = 0\nspacing = 1\nfriction_angle = 90\n",
               "joint_set[0].friction_angle", 8);
  expect_error(box + "[[joint_set]]\ndip = 9\ndip_direction = 0\nspacing = 1\nshear_stiffness = 0\n",
               "joint_set[0].shear_stiffness", 8);
  expect_error("[domain]\nmin = [0, 0, 0]\nmax = [1, 0, 1]\n", "domain.max", 3);
  expect_error(box + "colour = 3\n", "domain.colour", 4);
  expect_error(box + "[cut]\ntolerance = 0\n", "cut.tolerance", 5);
  expect_error(box + "[dfn]\np32 = 1\nexponent = 1\n", "dfn.exponent", 6);
}

TEST(ReadBlocks, CsvPolygons) {
  write_file(
      "polys.csv",
      "polygon,x,y,z,aperture\na,0,0,5,0.001\na,4,0,5,0.001\na,0,4,5,0.001\nb,0,0,1\nb,1,0,1\nb,1,1,1\nb,0,1,1\n");
  const Case c = read(
      "[domain]\nmin = [0, 0, 0]\nmax = [10, 10, 10]\n[[fracture]]\ncenter = [1, 1, 1]\nradius = 1\ndip = "
      "0\ndip_direction = 0\n[[fracture]]\ncsv = \"polys.csv\"\n");
  ASSERT_EQ(c.model.fractures.size(), 3u);
  EXPECT_TRUE(c.model.fractures[0].polygon.empty());
  ASSERT_EQ(c.model.fractures[1].polygon.size(), 3u);
  EXPECT_EQ(c.model.fractures[1].polygon[1], Vec3(4, 0, 5));
  EXPECT_EQ(c.model.fractures[1].aperture, 0.001);
  EXPECT_EQ(c.model.fractures[2].polygon.size(), 4u);
  EXPECT_EQ(c.model.fractures[2].aperture, 1e-4);
}

TEST(ReadBlocks, CsvErrorsNameTheCsvLine) {
  write_file("bad.csv", "cx,cy,cz,radius,dip,dip_direction\n1,2,3,4,5,6\n1,2,3,-4,5,6\n");
  try {
    read("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n[[fracture]]\ncsv = \"bad.csv\"\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "radius");
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(e.file().find("bad.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace talus::io
