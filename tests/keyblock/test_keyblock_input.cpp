// [keyblock] case reader: values land in KeyblockSettings, and bad input is an InputError naming the
// dotted key and saying what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "io/case.hpp"

using namespace talus;

namespace {

const char* kSets = R"(
[[joint_set]]
dip = 45.0
dip_direction = 105.0
spacing = 5.0
[[joint_set]]
dip = 70.0
dip_direction = 235.0
spacing = 5.0
friction_angle = 28.0
)";

const char* kThirdSet = R"(
[[joint_set]]
dip = 20.0
dip_direction = 300.0
spacing = 5.0
)";

std::string write_case(const std::string& name, const std::string& text) {
  // One folder per test process (CTest runs this file's tests in parallel).
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("talus_keyblock_input_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / (name + ".toml");
  std::ofstream(p) << "[case]\nstages = [\"keyblock\"]\n" << text;
  return p.string();
}

/// The InputError message of loading `text`, or "" if it loads.
std::string error_of(const std::string& name, const std::string& text) {
  try {
    io::load_case(write_case(name, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(KeyblockInput, SlopeCaseIsRead) {
  const io::Case c = io::load_case(write_case("slope", std::string(kSets) + R"(
[keyblock]
seismic_coefficient = 0.1
[keyblock.slope]
face_dip = 65
face_dip_direction = 185
upper_dip = 12
upper_dip_direction = 195
height = 40
[keyblock.slope.tension_crack]
distance = 3
[keyblock.water]
model = "tension_crack"
crack_depth = 2.5
[[keyblock.bolt]]
trend = 5
plunge = 10
capacity = 1e5
surface = "slope"
)"));
  const keyblock::KeyblockSettings& k = c.keyblock;
  EXPECT_TRUE(k.present);
  EXPECT_EQ(k.mode, "slope");
  EXPECT_DOUBLE_EQ(k.slope.face_dip, 65.0);
  EXPECT_DOUBLE_EQ(k.slope.height, 40.0);
  EXPECT_EQ(k.slope.joint_sets, (std::vector<int>{0, 1}));
  EXPECT_TRUE(k.slope.tension_crack);
  EXPECT_DOUBLE_EQ(k.slope.crack_dip, 90.0);
  EXPECT_DOUBLE_EQ(k.slope.crack_dip_direction, 185.0);  // defaults to the face's
  EXPECT_EQ(k.water.model, "tension_crack");
  EXPECT_DOUBLE_EQ(k.water.crack_depth, 2.5);
  ASSERT_EQ(k.bolts.size(), 1u);
  EXPECT_EQ(k.bolts[0].surface, "slope");
  EXPECT_DOUBLE_EQ(k.seismic_coefficient, 0.1);
  ASSERT_EQ(c.model.joint_sets.size(), 2u);
  EXPECT_EQ(c.model.joint_sets[1].strength.friction_angle.value_or(-1), 28.0);
}

TEST(KeyblockInput, TunnelShapes) {
  const io::Case c = io::load_case(write_case("tunnel", std::string(kSets) + kThirdSet + R"(
[keyblock]
mode = "tunnel"
[keyblock.tunnel]
trend = 30
shape = "circle"
radius = 3
segments = 12
)"));
  ASSERT_EQ(c.keyblock.tunnel.section.size(), 12u);
  EXPECT_NEAR(c.keyblock.tunnel.section[0][0], 3.0, 1e-12);
  const io::Case r = io::load_case(write_case("tunnel_rect", std::string(kSets) + kThirdSet + R"(
[keyblock]
mode = "tunnel"
[keyblock.tunnel]
trend = 30
section = [[0, 0], [4, 0], [4, 3], [0, 3]]
)"));
  EXPECT_EQ(r.keyblock.tunnel.section.size(), 4u);
}

TEST(KeyblockInput, BadInputNamesTheKey) {
  const std::string slope =
      std::string(kSets) + "[keyblock]\n[keyblock.slope]\nface_dip = 65\nface_dip_direction = 185\nheight = 40\n";
  EXPECT_NE(error_of("typo", slope + "heigth = 3\n").find("keyblock.slope.heigth"), std::string::npos);
  EXPECT_NE(error_of("index", slope + "joint_sets = [0, 4]\n").find("does not exist"), std::string::npos);
  EXPECT_NE(error_of("same", slope + "joint_sets = [1, 1]\n").find("keyblock.slope.joint_sets"), std::string::npos);
  EXPECT_NE(error_of("frac", slope + "joint_sets = [0.5]\n").find("joint-set index"), std::string::npos);
  EXPECT_NE(error_of("upper", slope + "upper_dip = 70\n").find("keyblock.slope.upper_dip"), std::string::npos);
  EXPECT_NE(
      error_of("dip",
               std::string(kSets) + "[keyblock]\n[keyblock.slope]\nface_dip = 95\nface_dip_direction = 0\nheight = 4\n")
          .find("keyblock.slope.face_dip"),
      std::string::npos);
  EXPECT_NE(
      error_of("noheight", std::string(kSets) + "[keyblock]\n[keyblock.slope]\nface_dip = 65\nface_dip_direction = 0\n")
          .find("keyblock.slope.height"),
      std::string::npos);
  EXPECT_NE(error_of("noslope", std::string(kSets) + "[keyblock]\nmode = \"slope\"\n").find("keyblock.slope"),
            std::string::npos);
  EXPECT_NE(error_of("mode", std::string(kSets) + "[keyblock]\nmode = \"dam\"\n").find("keyblock.mode"),
            std::string::npos);
  EXPECT_NE(error_of("crackwater", slope + "[keyblock.water]\nmodel = \"tension_crack\"\ncrack_depth = 1\n")
                .find("keyblock.water.model"),
            std::string::npos);
  EXPECT_NE(error_of("fp", slope + "[keyblock.water]\nmodel = \"face_pressure\"\nface_pressure = [1e4]\n")
                .find("one pressure per"),
            std::string::npos);
  EXPECT_NE(error_of("bolt", slope + "[[keyblock.bolt]]\ncapacity = -1\n").find("keyblock.bolt"), std::string::npos);
  EXPECT_NE(
      error_of("bolt_surface", slope + "[[keyblock.bolt]]\ncapacity = 1\nsurface = \"ceiling\"\n").find("surface"),
      std::string::npos);
  const std::string tunnel =
      std::string(kSets) + kThirdSet + "[keyblock]\nmode = \"tunnel\"\n[keyblock.tunnel]\ntrend = 10\n";
  EXPECT_NE(error_of("concave", tunnel + "section = [[0,0],[2,0],[1,0.2],[2,2],[0,2]]\n").find("not convex"),
            std::string::npos);
  EXPECT_NE(error_of("flat", tunnel + "section = [[0,0],[1,1],[2,2]]\n").find("keyblock.tunnel.section"),
            std::string::npos);
  EXPECT_NE(error_of("nosection", tunnel).find("keyblock.tunnel.section"), std::string::npos);
  EXPECT_NE(error_of("seismic",
                     std::string(kSets) + kThirdSet +
                         "[keyblock]\nmode = \"tunnel\"\nseismic_coefficient = 0.1\n[keyblock.tunnel]\ntrend = 10\n"
                         "shape = \"circle\"\nradius = 2\n")
                .find("keyblock.seismic_trend"),
            std::string::npos);
  EXPECT_NE(
      error_of("twosets",
               std::string(kSets) +
                   "[keyblock]\nmode = \"tunnel\"\n[keyblock.tunnel]\ntrend = 10\nshape = \"circle\"\nradius = 2\n")
          .find("three"),
      std::string::npos);
}
