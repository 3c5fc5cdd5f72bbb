// The bad-input table of docs/reliability.md: each row runs the real `talus` executable on a hostile
// case or environment and checks the exit code (2 bad input, 1 I/O failure), that the message names the
// file, line and key, and that no partial or corrupt result file is left behind.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_talus.hpp"

namespace fs = std::filesystem;

namespace {

using Result = talus::testing::CliResult;
using talus::testing::slurp;

/// A case that cuts a 10 m cube by `extra` (TOML appended after [domain]).
std::string cube_case(const std::string& extra) {
  return "[domain]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [10.0, 10.0, 10.0]\n" + extra;
}

/// Every regular file below `dir` whose name ends in ".tmp" (a temporary left by a failed atomic write).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  if (!fs::exists(dir)) return t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".tmp") t.push_back(e.path().string());
  return t;
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
        ("talus_reliability_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    for (const auto& m : mounts_) ::umount(m.c_str());
    fs::remove_all(dir_);
  }

  /// Runs `talus <args>` in dir_ under `timeout -s KILL <seconds>` and captures exit code and output.
  Result talus(const std::string& args, int seconds = 60) {
    return talus::testing::run_talus(dir_, TALUS_EXE, args, seconds);
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  /// Mounts a tmpfs of `kib` KiB at dir_/name (options appended); false if this process may not mount.
  bool mount_tmpfs(const std::string& name, int kib, const std::string& options = "") {
    const fs::path m = dir_ / name;
    fs::create_directories(m);
    const std::string opts = "size=" + std::to_string(kib) + "k" + (options.empty() ? "" : "," + options);
    if (::mount("tmpfs", m.c_str(), "tmpfs", 0, opts.c_str()) != 0) return false;
    mounts_.push_back(m.string());
    return true;
  }

  fs::path dir_;
  std::vector<std::string> mounts_;
};

/// One row of the table: a case file, the exit code it must get and the pieces its message must contain.
struct Row {
  const char* name;
  std::string toml;
  int code;
  std::vector<std::string> message;
};

void PrintTo(const Row& r, std::ostream* os) { *os << r.name; }

class BadCase : public BadInput, public ::testing::WithParamInterface<Row> {};

TEST_P(BadCase, ExitCodeAndMessageAndNoResults) {
  const Row& row = GetParam();
  write(std::string(row.name) + ".toml", row.toml);
  const Result r = talus(std::string("cut ") + row.name + ".toml --out out --quiet", 30);
  EXPECT_EQ(r.code, row.code) << r.err;
  for (const auto& piece : row.message)
    EXPECT_NE(r.err.find(piece), std::string::npos) << "missing '" << piece << "' in: " << r.err;
  // A refused case writes no result file and no temporary; its summary.json says why.
  EXPECT_FALSE(fs::exists(dir_ / "out/results.h5"));
  EXPECT_TRUE(temporaries(dir_).empty());
  if (fs::exists(dir_ / "out/summary.json")) {
    const auto s = nlohmann::json::parse(slurp(dir_ / "out/summary.json"));
    EXPECT_EQ(s.value("status", ""), "bad_input");
    EXPECT_FALSE(s.value("error", "").empty());
  }
}

const std::string kSet = "[[joint_set]]\ndip_direction = 0.0\n";

INSTANTIATE_TEST_SUITE_P(
    Table, BadCase,
    ::testing::Values(
        // Malformed TOML: the parser's line is reported.
        Row{"unclosed_table", "seed = 1\n[domain\ntype = \"box\"\n", 2, {"unclosed_table.toml:2:", "not valid TOML"}},
        Row{"unterminated_string", "[case]\nname = \"abc\n", 2, {"unterminated_string.toml:2:", "not valid TOML"}},
        Row{"duplicate_key", "seed = 1\nseed = 2\n", 2, {"duplicate_key.toml", "not valid TOML"}},
        Row{"binary_garbage", std::string("\x00\xff\xfe[\x01", 5), 2, {"binary_garbage.toml", "not valid TOML"}},
        // Invalid UTF-8 inside a literal string (finding 17: toml11 read past its buffer).
        Row{"invalid_utf8",
            "[case]\n'name\xff\xff' = 1\n",
            2,
            {"invalid_utf8.toml:2: not valid TOML: byte 0xFF at column 6 is not valid UTF-8"}},
        // Wrong ranges and types.
        Row{"dip_95",
            cube_case(kSet + "dip = 95.0\nspacing = 1.0\n"),
            2,
            {"dip_95.toml:7:", "'joint_set[0].dip'", "[0, 90]"}},
        Row{"dip_direction_360",
            cube_case("[[joint_set]]\ndip = 10.0\ndip_direction = 360.0\nspacing = 1.0\n"),
            2,
            {"dip_direction_360.toml:7:", "'joint_set[0].dip_direction'", "[0, 360)"}},
        Row{"negative_spacing", cube_case(kSet + "dip = 10.0\nspacing = -1.0\n"), 2, {"'joint_set[0].spacing'", "> 0"}},
        Row{"spacing_string", cube_case(kSet + "dip = 10.0\nspacing = \"wide\"\n"), 2, {"'joint_set[0].spacing'"}},
        Row{"min_two_numbers",
            "[domain]\ntype = \"box\"\nmin = [0.0, 0.0]\nmax = [1.0, 1.0, 1.0]\n",
            2,
            {"min_two_numbers.toml:3:", "'domain.min'"}},
        Row{"domain_type_sphere", "[domain]\ntype = \"sphere\"\n", 2, {"domain_type_sphere.toml:2:", "'domain.type'"}},
        // Degenerate geometry.
        Row{"zero_size_domain",
            "[domain]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.0, 1.0, 1.0]\n",
            2,
            {"zero_size_domain.toml:4:", "'domain.max'", "degenerate"}},
        Row{"inverted_domain",
            "[domain]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [1.0, -1.0, 1.0]\n",
            2,
            {"'domain.max'", "degenerate"}},
        Row{"collinear_prism_section",
            "[domain]\ntype = \"prism\"\nsection = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]\nextrusion = "
            "[0.0, 1.0, 0.0]\n",
            2,
            {"collinear_prism_section.toml", "'domain.section'", "no area"}},
        Row{"spacing_1e-12",
            cube_case(kSet + "dip = 30.0\nspacing = 1e-12\n"),
            2,
            {"'joint_set[0].spacing'", "planes"}},
        // Huge counts that are refused up front.
        Row{"dfn_p32_1e9", cube_case("[dfn]\np32 = 1e9\n"), 2, {"'dfn.p32'", "discs"}},
        // NaN and infinity written in TOML.
        Row{"nan_domain",
            "[domain]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [nan, 1.0, 1.0]\n",
            2,
            {"nan_domain.toml:4:", "'domain.max'", "finite", "nan"}},
        Row{"inf_domain",
            "[domain]\ntype = \"box\"\nmin = [-inf, 0.0, 0.0]\nmax = [1.0, 1.0, 1.0]\n",
            2,
            {"inf_domain.toml:3:", "'domain.min'", "finite"}},
        Row{"nan_spacing",
            cube_case(kSet + "dip = 10.0\nspacing = nan\n"),
            2,
            {"nan_spacing.toml:8:", "'joint_set[0].spacing'", "nan"}},
        Row{"inf_spacing", cube_case(kSet + "dip = 10.0\nspacing = inf\n"), 2, {"'joint_set[0].spacing'", "finite"}},
        Row{"nan_dip",
            cube_case(kSet + "dip = nan\nspacing = 1.0\n"),
            2,
            {"nan_dip.toml:7:", "'joint_set[0].dip'", "nan"}},
        Row{"inf_origin",
            cube_case(kSet + "dip = 10.0\nspacing = 1.0\norigin = [inf, 0.0, 0.0]\n"),
            2,
            {"inf_origin.toml:9:", "'joint_set[0].origin'", "finite"}},
        Row{"inf_seed", "seed = inf\n", 2, {"inf_seed.toml:1:", "'seed'", "integer"}},
        // Boundary conditions, initialisation and mass scaling.
        Row{"face_rule_glued",
            cube_case("[boundary_conditions]\nbase = \"glued\"\n"),
            2,
            {"face_rule_glued.toml:6:", "'boundary_conditions.base'", "fixed", "roller"}},
        Row{"boundary_unknown_surface",
            cube_case("[[boundary]]\nsurface = \"slope\"\npressure = 1e5\n"),
            2,
            {"'boundary[0].surface'", "unknown face 'slope'", "slope_face"}},
        Row{"loaded_face_without_load",
            cube_case("[boundary_conditions]\ntop = \"loaded\"\n"),
            2,
            {"'boundary_conditions.top'", "needs a [[boundary]] with surface = \"top\""}},
        Row{"load_on_a_fixed_face",
            cube_case("[[boundary]]\nsurface = \"base\"\npressure = 1e5\n"),
            2,
            {"'boundary[0].surface'", "is fixed by default", "would do nothing"}},
        Row{"block_rule_without_blocks",
            cube_case("[[boundary_conditions.blocks]]\nrule = \"fixed\"\n"),
            2,
            {"'boundary_conditions.blocks[0].ids'", "region_min"}},
        Row{"mass_scaling_in_a_relaxation",
            cube_case("[mechanics]\nmass_scaling = \"added_mass\"\n"),
            2,
            {"'mechanics.mass_scaling'", "density_scaling"}},
        Row{"elastic_first_in_a_dynamic_run",
            cube_case("[mechanics]\nmode = \"dynamic\"\ntime = 1.0\ninitialisation = \"elastic_first\"\n"),
            2,
            {"'mechanics.initialisation'", "gravity_ramp"}},
        Row{"tunnel_larger_than_the_domain",
            "[domain]\ntype = \"tunnel\"\nmin = [0.0, 0.0, 0.0]\nmax = [10.0, 10.0, 10.0]\n[domain.tunnel]\nradius = "
            "30.0\ncenter = [5.0, 5.0, 5.0]\n",
            2,
            {"'domain.tunnel'", "removes the whole domain"}},
        Row{"slope_height_twice",
            "[[joint_set]]\ndip = 40.0\ndip_direction = 90.0\nspacing = 1.0\n[[joint_set]]\ndip = 60.0\ndip_direction "
            "= "
            "180.0\nspacing = 1.0\n[keyblock.slope]\nface_dip = 60.0\nface_dip_direction = 90.0\nheight = "
            "10.0\nheight_plane1 = 9.0\n",
            2,
            {"'keyblock.slope.height'", "height_plane1"}},
        Row{"saturated_wedge_with_a_crack",
            "[[joint_set]]\ndip = 40.0\ndip_direction = 60.0\nspacing = 1.0\n[[joint_set]]\ndip = 60.0\ndip_direction "
            "= "
            "120.0\nspacing = 1.0\n[keyblock.slope]\nface_dip = 60.0\nface_dip_direction = 90.0\nheight = "
            "10.0\n[keyblock.slope.tension_crack]\ndistance = 2.0\n[keyblock.water]\nmodel = \"saturated_wedge\"\n",
            2,
            {"'keyblock.water.model'", "without a tension crack"}}),
    [](const ::testing::TestParamInfo<Row>& info) {
      std::string n = info.param.name;
      std::replace(n.begin(), n.end(), '-', '_');
      return n;
    });

/// `a = [[[...]]]` nested `depth` deep.
std::string nested_array(int depth) { return "a = " + std::string(depth, '[') + std::string(depth, ']') + "\n"; }

// 60 levels of nested arrays parse and are reported as an unknown key; 1000 levels are refused by the
// nesting bound (64) with the file and line.
TEST_F(BadInput, DeeplyNestedArrayIsAnUnknownKey) {
  write("c.toml", nested_array(60));
  Result r = talus("check c.toml");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("c.toml:1: key 'a': unknown key"), std::string::npos) << r.err;
  write("c.toml", nested_array(1000));
  r = talus("check c.toml");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("c.toml:1: arrays or inline tables nested more than 64 levels deep"), std::string::npos)
      << r.err;
}

// The case reader bounds the nesting depth (64) before toml11's recursive parser runs; 100000 levels
// used to overflow the stack (SIGSEGV, exit 139).
TEST_F(BadInput, NestingThatWouldOverflowTheStackIsBadInput) {
  write("c.toml", nested_array(100000));
  const Result r = talus("check c.toml");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("c.toml:1:"), std::string::npos) << r.err;
}

TEST_F(BadInput, NanThroughSetNamesTheOverride) {
  write("c.toml", cube_case(kSet + "dip = 10.0\nspacing = 1.0\n"));
  const Result r = talus("cut c.toml --out out --quiet --set 'joint_set[0].spacing=nan'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("'joint_set[0].spacing'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out/results.h5"));
}

TEST_F(BadInput, CoplanarPolyhedronBlockIsRefusedAtItsTable) {
  write("c.toml",
        "[mechanics]\n[[block]]\nshape = \"polyhedron\"\n"
        "vertices = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.5, 0.5, 0.0]]\n"
        "position = [0.0, 0.0, 1.0]\n");
  const Result r = talus("check c.toml");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("c.toml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'block[0].vertices'"), std::string::npos) << r.err;
}

// A joint set whose planes fall on the box faces (z = 0 and z = 10) and at z = 2.5, 5, 7.5: the planes
// on the faces must add no zero-thickness block. Exactly 4 slabs of 10 x 10 x 2.5 = 250 m^3; the volume
// sum is exact up to rounding of a few additions (1e-9 relative).
TEST_F(BadInput, JointSetThroughDomainFacesGivesNoSliver) {
  write("c.toml", cube_case(kSet + "dip = 0.0\nspacing = 2.5\norigin = [0.0, 0.0, 0.0]\n"));
  const Result r = talus("cut c.toml --out out --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(slurp(dir_ / "out/summary.json"));
  EXPECT_EQ(s["blocks"]["count"].get<int>(), 4);
  EXPECT_NEAR(s["blocks"]["volume_total"].get<double>(), 1000.0, 1e-9 * 1000.0);
  EXPECT_NEAR(s["blocks"]["volume_min"].get<double>(), 250.0, 1e-9 * 250.0);
}

// 10 km cube, three orthogonal sets at 1 m: 1e4 planes per set (each under the 2e6-plane limit) but
// 1e12 blocks. The cutter should refuse this before cutting (it does not yet: see
// TrillionBlocksAreRefusedUpFront). What must hold today: the run can be stopped (SIGKILL after
// 3 s), and being stopped while cutting leaves no result file and no temporary behind.
TEST_F(BadInput, TrillionBlocksStoppedByTimeoutLeaveNoPartialFiles) {
  write("c.toml",
        "[domain]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [1e4, 1e4, 1e4]\n"
        "[[joint_set]]\ndip = 0.0\ndip_direction = 0.0\nspacing = 1.0\n"
        "[[joint_set]]\ndip = 90.0\ndip_direction = 0.0\nspacing = 1.0\n"
        "[[joint_set]]\ndip = 90.0\ndip_direction = 90.0\nspacing = 1.0\n");
  const Result r = talus("cut c.toml --out out --quiet", 3);
  EXPECT_TRUE(r.code == 2 || r.code == 137) << "exit " << r.code << ": " << r.err;  // 137 = SIGKILL by timeout
  EXPECT_FALSE(fs::exists(dir_ / "out/results.h5"));
  EXPECT_TRUE(temporaries(dir_).empty());
}

// blocks::cut bounds the block count (cut.max_blocks) before it cuts.
TEST_F(BadInput, TrillionBlocksAreRefusedUpFront) {
  write("c.toml",
        "[domain]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [1e4, 1e4, 1e4]\n"
        "[[joint_set]]\ndip = 0.0\ndip_direction = 0.0\nspacing = 1.0\n"
        "[[joint_set]]\ndip = 90.0\ndip_direction = 0.0\nspacing = 1.0\n"
        "[[joint_set]]\ndip = 90.0\ndip_direction = 90.0\nspacing = 1.0\n");
  const Result r = talus("cut c.toml --out out --quiet", 20);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("blocks"), std::string::npos) << r.err;
}

TEST_F(BadInput, OutputFolderThatCannotBeCreatedIsAnIoError) {
  write("c.toml", cube_case(""));
  const Result r = talus("cut c.toml --out /proc/talus_cannot_exist --quiet");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("/proc/talus_cannot_exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists("/proc/talus_cannot_exist"));
}

TEST_F(BadInput, ReadOnlyOutputFolderIsAnIoError) {
  // root ignores permission bits, so a read-only tmpfs is used when this process may mount; otherwise
  // (non-root) a mode 0555 folder.
  const fs::path ro = dir_ / "ro";
  const bool mounted = mount_tmpfs("ro", 64, "ro");
  if (!mounted) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root without permission to mount a read-only tmpfs";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::others_read);
  }
  write("c.toml", cube_case(""));
  const Result r = talus("cut c.toml --out ro/out --quiet");
  if (!mounted) fs::permissions(ro, fs::perms::owner_all);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("ro/out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(ro / "out"));
}

// A tmpfs of 64 KiB: a small cut (4 blocks) fits, the default case (three joint sets, ~130 KiB of
// results.h5) does not. The failed run must leave the previous results.h5 and results.xdmf byte for byte
// as they were, and its summary.json must record the failure (status "error", the cause).
TEST_F(BadInput, FullDiskKeepsPreviousResultsIntact) {
  if (!mount_tmpfs("disk", 64)) GTEST_SKIP() << "no permission to mount a tmpfs";
  write("small.toml", cube_case(kSet + "dip = 0.0\nspacing = 2.5\norigin = [0.0, 0.0, 0.0]\n"));
  ASSERT_EQ(talus("cut small.toml --out disk/r --quiet").code, 0);
  const std::vector<std::string> names = {"results.h5", "results.xdmf"};
  std::vector<std::string> before;
  for (const auto& n : names) before.push_back(slurp(dir_ / "disk/r" / n));
  const Result r = talus("cut '" TALUS_REPO_DIR "/cases/default.toml' --out disk/r --quiet");
  EXPECT_NE(r.code, 0);
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(slurp(dir_ / "disk/r" / names[i]), before[i]) << names[i];
  const auto s = nlohmann::json::parse(slurp(dir_ / "disk/r/summary.json"));
  EXPECT_EQ(s["status"], "error");
  EXPECT_NE(s["error"].get<std::string>().find("No space left on device"), std::string::npos);
}

// results.h5 is built in memory and written in one checked write: a full disk is an I/O error (exit 1)
// and leaves no temporary (it used to segfault at exit inside HDF5 and leave results.h5.tmp).
TEST_F(BadInput, FullDiskIsAnIoErrorWithNoTemporaryLeft) {
  if (!mount_tmpfs("disk", 64)) GTEST_SKIP() << "no permission to mount a tmpfs";
  const Result r = talus("cut '" TALUS_REPO_DIR "/cases/default.toml' --out disk/r --quiet");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_TRUE(temporaries(dir_ / "disk").empty());
}

// write_file_atomic writes to a non-regular target directly: `--json` naming a device must not rename a
// temporary over the node (as root that used to replace the device by a regular file, exit 0). A private
// copy of /dev/full is used so the test cannot damage /dev.
TEST_F(BadInput, SummaryToFullDeviceIsAnIoErrorAndKeepsTheDevice) {
  const fs::path dev = dir_ / "full";
  if (::mknod(dev.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) GTEST_SKIP() << "cannot create a device node";
  write("c.toml", cube_case(""));
  const Result r = talus("cut c.toml --out out --json full --quiet");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_character_file(dev));
}

}  // namespace
