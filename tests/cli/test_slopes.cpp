// Slopes that move, end to end through `talus run` (docs/cases/engine.md, [boundary_conditions]; docs/engine.md,
// "Results that cannot be right"): a wedge under a 70-degree face slides as the closed form says (the old
// rule, "fixed when the outward normal has z < 0.5", held it), boundary-condition counts and warnings name
// their rule, and results that cannot be right are warnings or numerical failures naming the blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/run_talus.hpp"

namespace fs = std::filesystem;

namespace {

using Result = talus::testing::CliResult;
using talus::testing::slurp;

class Slopes : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
        ("talus_test_slopes_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  Result talus(const std::string& args) { return talus::testing::run_talus(dir_, TALUS_EXE, args, 120); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  nlohmann::json summary(const std::string& out) { return nlohmann::json::parse(slurp(dir_ / out / "summary.json")); }
  fs::path dir_;
};

// Two joint sets dipping 50 towards 045 and 135 cut a wedge out of a 70-degree face looking east; their line of
// intersection plunges atan(tan 50 cos 45) = 40.1 deg towards 090. Friction 25 deg.
const char* kWedgeCase = R"(
[case]
name = "wedge70"
stages = ["cut", "keyblock", "mechanics"]
[domain]
type = "slope"
min = [0.0, 0.0, 0.0]
max = [16.0, 12.0, 10.0]
face_dip = 70.0
face_dip_direction = 90.0
face_point = [12.0, 6.0, 5.0]
[joint]
friction_angle = 25.0
normal_stiffness = 1e9
shear_stiffness = 1e9
[[joint_set]]
dip = 50.0
dip_direction = 45.0
spacing = 40.0
origin = [12.9, 6.0, 6.5]
[[joint_set]]
dip = 50.0
dip_direction = 135.0
spacing = 40.0
origin = [12.9, 6.0, 6.5]
[keyblock]
mode = "slope"
[keyblock.slope]
face_dip = 70.0
face_dip_direction = 90.0
height = 10.0
[mechanics]
mode = "dynamic"
time = 0.2
)";

}  // namespace

// The screen flags the three pieces of the wedge (sliding on both planes, FS 0.658); with the default
// conditions (slope face free) they slide 0.5 (1 - FS) g sin(40.1 deg) t^2 = 4.32 cm in 0.2 s along the line
// of intersection, within 7 % (the release of blocks that start exactly touching, and the pieces pushing
// each other; measured +2.5, +2.5 and +5.6 %). Under the
// old rule they were fixed (0 m). The summary counts each rule's faces and blocks.
TEST_F(Slopes, WedgeUnderASteepFaceSlidesAsTheClosedFormSays) {
  write("w.toml", kWedgeCase);
  const Result r = talus("run w.toml --out o --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = summary("o");
  const auto& flagged = s["mechanics"]["keyblock_flagged"];
  ASSERT_EQ(flagged.size(), 3u);
  const double fs = s["keyblock"]["screen"]["exposed"][1]["fs"].get<double>();
  EXPECT_NEAR(fs, 0.6583, 1e-4);
  const double plunge = std::atan(std::tan(50.0 * M_PI / 180) * std::cos(M_PI / 4));
  const double t = s["mechanics"]["time"].get<double>();
  const double expected = 0.5 * (1 - fs) * 9.81 * std::sin(plunge) * t * t;
  for (const auto& b : flagged) {
    EXPECT_FALSE(b["fixed"].get<bool>());
    const auto& d = b["displacement"];
    const double along = d[0].get<double>() * std::cos(plunge) - d[2].get<double>() * std::sin(plunge);
    EXPECT_NEAR(along, expected, 0.07 * expected) << "block " << b["id"];
  }
  const auto& bc = s["mechanics"]["boundary_conditions"];
  EXPECT_EQ(bc["fixed_blocks"], 1);
  EXPECT_EQ(bc["roller_blocks"], 2);
  EXPECT_EQ(bc["free_blocks"], 1);
  bool slope_face = false;
  for (const auto& rule : bc["rules"])
    if (rule["rule"] == "slope_face") {
      slope_face = true;
      EXPECT_EQ(rule["action"], "free");
      EXPECT_EQ(rule["blocks"], 3);
    }
  EXPECT_TRUE(slope_face);
  EXPECT_FALSE(s.contains("warnings")) << s["warnings"];
}

// The same case with the slope face fixed: nothing can move (warned, naming the rules and their counts),
// each flagged block is fixed (warned, naming the block and the rule), and the convergence chart, with no
// unbalanced force to draw, says why it is empty.
TEST_F(Slopes, FixedFreeSurfaceIsWarnedNamingTheRule) {
  write("w.toml", kWedgeCase);
  const Result r = talus("run w.toml --out o --quiet --set 'boundary_conditions.slope_face=\"fixed\"'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no block can move: all 4 blocks are fixed, by base (1 block), slope_face (3 blocks)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(
      r.err.find("block 1 is one the key-block screen flags for a dynamic check (it can move), but it is fixed by "
                 "boundary_conditions.slope_face = \"fixed\" (set in the case)"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("no block is free, so there is no unbalanced force"), std::string::npos) << r.err;
  EXPECT_EQ(summary("o")["warnings"].size(), 5u);
}

namespace {

/// A fixed 4 x 4 x 1 m plate with its top at z = 0 and a 1 m cube (name "cube") with its centre at z = `z`.
std::string plate_and_cube(double z, const std::string& cube_extra = "", const std::string& mechanics = "") {
  return "[case]\nstages = [\"mechanics\"]\n[joint]\nnormal_stiffness = 1e9\nshear_stiffness = 1e9\n[mechanics]\n" +
      mechanics + "\n[[block]]\nname = \"plate\"\nsize = [4.0, 4.0, 1.0]\nposition = [0.0, 0.0, -0.5]\nfixed = true\n" +
      "[[block]]\nname = \"cube\"\nsize = [1.0, 1.0, 1.0]\nposition = [0.0, 0.0, " + std::to_string(z) + "]\n" +
      cube_extra;
}

}  // namespace

// One free block and nothing fixed: said at the start (before the run goes to its step limit).
TEST_F(Slopes, UnsupportedBlockIsWarnedAtTheStart) {
  write("c.toml",
        "[case]\nstages = [\"mechanics\"]\n[mechanics]\nmax_steps = 2000\n[[block]]\nsize = [1, 1, 1]\nposition = [0, "
        "0, 0]\n");
  const Result r = talus("run c.toml --out o --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("nothing supports the blocks"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("will run to max_steps"), std::string::npos) << r.err;
  EXPECT_EQ(summary("o")["mechanics"]["stop_reason"], "step limit");
}

// A cube given 1e6 m/s towards the plate moves several times its size per step: exit 3 naming it (before,
// it passed through the plate and the run reported convergence).
TEST_F(Slopes, BlockFasterThanItsSizePerStepIsANumericalFailure) {
  write("c.toml", plate_and_cube(0.5, "velocity = [0.0, 0.0, -1e6]\n"));
  const Result r = talus("run c.toml --out o --quiet");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("block 'cube' (id 1) moved"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of its size"), std::string::npos) << r.err;
  EXPECT_EQ(summary("o")["status"], "numerical_failure");
}

// A coordinate off by a factor 1000 (z = 0.0005 instead of 0.5): the cube starts half inside the plate. That
// is named as an overlap at the start and, as a block inside another, a numerical failure naming the pair.
// A small overlap (1 cm, above 1 % of the cube's size) is only a warning naming the pair.
TEST_F(Slopes, OverlapAtTheStartIsNamedAndABlockInsideAnotherIsAFailure) {
  write("c.toml", plate_and_cube(0.0005));
  Result r = talus("run c.toml --out o --quiet");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("block 'cube' (id 1) is inside block 'plate' (id 0)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("check their coordinates"), std::string::npos) << r.err;
  write("c.toml", plate_and_cube(0.49, "", "max_steps = 200"));
  r = talus("run c.toml --out o --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("blocks 'plate' (id 0) and 'cube' (id 1) overlap by "), std::string::npos) << r.err;
}

// A dynamic run says that it reached its time, not that it converged.
// Added-mass scaling reports what it added; above 2 % of the free mass it warns (on the cut slope of
// cases/keyblock/slope_screen.toml, 3 % moves the largest flagged block by 13 % against the unscaled run:
// docs/performance/engine.md, "Mass scaling"). The solver meets the limit exactly (1e-9 relative).
TEST_F(Slopes, MassScalingAboveTwoPercentIsWarned) {
  write("w.toml", kWedgeCase);
  for (const double limit : {0.01, 0.05}) {
    const std::string out = "o" + std::to_string(static_cast<int>(100 * limit));
    const Result r = talus("run w.toml --out " + out +
                           " --quiet --set mechanics.time=0.005 --set 'mechanics.mass_scaling=\"added_mass\"'"
                           " --set mechanics.mass_scaling_limit=" +
                           std::to_string(limit));
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json s = summary(out);
    const nlohmann::json& ms = s["mechanics"]["mass_scaling"];
    EXPECT_EQ(ms["method"], "added_mass");
    EXPECT_NEAR(ms["added_fraction"].get<double>(), limit, 1e-9 * limit);
    EXPECT_GT(ms["step_gain"].get<double>(), 1.0);
    bool warned = false;
    for (const auto& w : s.value("warnings", nlohmann::json::array()))
      warned = warned || w.get<std::string>().find("mechanics.mass_scaling_limit") != std::string::npos;
    EXPECT_EQ(warned, limit > 0.02) << "limit " << limit;
  }
}

TEST_F(Slopes, DynamicRunReportsTimeReachedNotConverged) {
  const Result r =
      talus("run " + std::string(TALUS_SOURCE_DIR) + "/cases/verification/inclined_block.toml --out o --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json m = summary("o")["mechanics"];  // a copy
  EXPECT_TRUE(m["time_reached"].get<bool>());
  EXPECT_FALSE(m.contains("converged"));
  EXPECT_FALSE(m["in_equilibrium"].get<bool>());  // the cube is sliding
  EXPECT_EQ(m["initialisation"]["method"], "none");
}

// "results in DIR/" lists what this run wrote; files an earlier run of another case left are named as older
// ones, and --clean removes them.
TEST_F(Slopes, ResultsListOnlyWhatThisRunWrote) {
  const std::string src = TALUS_SOURCE_DIR;
  ASSERT_EQ(talus("run " + src + "/cases/verification/inclined_block.toml --out o --quiet").code, 0);
  Result r = talus("run " + src + "/cases/keyblock/slope_wedge.toml --out o --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("results in o/: summary.json\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("older files in o/ not written by this run: mechanics_convergence.dat"), std::string::npos)
      << r.out;
  r = talus("run " + src + "/cases/keyblock/slope_wedge.toml --out o --quiet --clean");
  EXPECT_NE(r.out.find("removed older files (--clean): mechanics_convergence.dat"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "o" / "mechanics_history.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "o" / "summary.json"));
}

// keyblock.planes echoes the dips as given (30, not the 29.999999999999993 of a normal turned back into angles).
TEST_F(Slopes, KeyblockPlanesEchoTheInputDips) {
  write(
      "k.toml",
      "[case]\nstages = [\"keyblock\"]\n[[joint_set]]\ndip = 30.0\ndip_direction = 95.0\nspacing = 1.0\n[[joint_set]]\n"
      "dip = 70.0\ndip_direction = 250.0\nspacing = 1.0\n[keyblock.slope]\nface_dip = 60.0\nface_dip_direction = "
      "180.0\nheight = 10.0\n");
  ASSERT_EQ(talus("run k.toml --out o --quiet").code, 0);
  const nlohmann::json s = summary("o");
  const auto& planes = s["keyblock"]["planes"];
  EXPECT_EQ(planes[0]["dip"].get<double>(), 30.0);
  EXPECT_EQ(planes[0]["dip_direction"].get<double>(), 95.0);
  EXPECT_EQ(planes[1]["dip"].get<double>(), 70.0);
}
