// End-to-end tests of the `talus` command line: exit codes, error messages naming file, line and key,
// --set, --version, summary.json. Each test runs the real executable in a fresh temporary folder.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "core/version.hpp"
#include "io/hdf5.hpp"
#include "support/run_talus.hpp"

namespace fs = std::filesystem;

namespace {

using Result = talus::testing::CliResult;
using talus::testing::slurp;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("talus_test_cli_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs `talus <args>` in dir_ and captures exit code, stdout and stderr.
  Result talus(const std::string& args) { return talus::testing::run_talus(dir_, TALUS_EXE, args); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  static std::string bad(const std::string& name) { return std::string(TALUS_SOURCE_DIR) + "/cases/bad/" + name; }

  fs::path dir_;
};

}  // namespace

TEST_F(Cli, UnknownKeyIsBadInputNamingKeyAndLine) {
  const Result r = talus("check " + bad("unknown_key.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown_key.toml:5:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'case.nmae'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key"), std::string::npos) << r.err;
}

TEST_F(Cli, WrongTypeIsBadInputNamingKeyAndLine) {
  const Result r = talus("check " + bad("wrong_type.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("wrong_type.toml:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'seed'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected an integer"), std::string::npos) << r.err;
}

TEST_F(Cli, OutOfRangeIsBadInputNamingKeyAndLine) {
  const Result r = talus("check " + bad("out_of_range.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("out_of_range.toml:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'seed'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("got -5"), std::string::npos) << r.err;
}

TEST_F(Cli, UnreadableTomlIsBadInputNamingLine) {
  const Result r = talus("check " + bad("unreadable.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unreadable.toml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not valid TOML"), std::string::npos) << r.err;
}

TEST_F(Cli, MissingFileIsBadInput) {
  const Result r = talus("run does_not_exist.toml --out res");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("does_not_exist.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownStageIsBadInputNamingKeyAndLine) {
  const Result r = talus("check " + bad("bad_stage.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad_stage.toml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'case.stages'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"fly\""), std::string::npos) << r.err;
}

TEST_F(Cli, CaseNameThatIsNotAFolderNameIsBadInput) {
  const Result r = talus("check " + bad("bad_name.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad_name.toml:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'case.name'"), std::string::npos) << r.err;
}

TEST_F(Cli, CaseWithoutStagesIsBadInput) {
  const Result r = talus("check " + bad("no_stage.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'case.stages'"), std::string::npos) << r.err;
}

TEST_F(Cli, BadCommandLineIsBadInput) {
  EXPECT_EQ(talus("").code, 2);                        // no subcommand
  EXPECT_EQ(talus("frobnicate x.toml").code, 2);       // unknown subcommand
  EXPECT_EQ(talus("run x.toml --threads 0").code, 2);  // out of range option
}

TEST_F(Cli, SetOverridesNestedKeyAndIsEchoedInSummary) {
  write("c.toml", "seed = 4\n[case]\nname = \"before\"\nstages = [\"cut\"]\n");
  const Result r =
      talus("check c.toml --set case.name=after --set 'case.description=\"two words\"' --set seed=9 --json s.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("'after'"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(dir_ / "s.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["case"]["case"]["name"], "after");
  EXPECT_EQ(j["case"]["case"]["description"], "two words");
  EXPECT_EQ(j["case"]["seed"], 9);
}

TEST_F(Cli, BadOverrideNamesSetAndKey) {
  write("c.toml", "seed = 4\n[case]\nstages = [\"cut\"]\n");
  Result r = talus("check c.toml --set seed=minus");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set: key 'seed': expected an integer"), std::string::npos) << r.err;
  r = talus("check c.toml --set cas.name=x");  // misspelt table, created by --set
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set: key 'cas': unknown key"), std::string::npos) << r.err;
  r = talus("check c.toml --set noequals");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("key.path=value"), std::string::npos) << r.err;
}

TEST_F(Cli, VersionNamesTalusAndEveryDependency) {
  const Result r = talus("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find(std::string("Talus ") + talus::kVersion), std::string::npos) << r.out;
  for (const char* dep : {"Eigen", "CGAL", "FCL", "libccd", "HDF5", "toml11", "CLI11", "nlohmann_json"}) {
    // "<name> <major>.<minor>": each dependency with a version number from its own headers or library.
    const std::regex line(std::string("\\n +") + dep + " +[0-9]+\\.[0-9]+");
    EXPECT_TRUE(std::regex_search(r.out, line)) << dep << " missing in\n" << r.out;
  }
}

TEST_F(Cli, SummaryIsWrittenOnFailureWithStatusAndMessage) {
  const Result r = talus("run " + bad("unknown_key.toml") + " --out res");
  EXPECT_EQ(r.code, 2);
  const auto j = nlohmann::json::parse(slurp(dir_ / "res" / "summary.json"));
  EXPECT_EQ(j["status"], "bad_input");
  EXPECT_EQ(j["talus_version"], talus::kVersion);
  EXPECT_NE(j["error"].get<std::string>().find("case.nmae"), std::string::npos);
  EXPECT_TRUE(j["timing"].contains("total_s"));
  EXPECT_FALSE(fs::exists(dir_ / "res" / "summary.json.tmp"));
}

TEST_F(Cli, JsonOptionChoosesSummaryPath) {
  const Result r = talus("run " + bad("wrong_type.toml") + " --out res --json deep/er/sum.json");
  EXPECT_EQ(r.code, 2);
  const auto j = nlohmann::json::parse(slurp(dir_ / "deep" / "er" / "sum.json"));
  EXPECT_EQ(j["status"], "bad_input");
  EXPECT_FALSE(fs::exists(dir_ / "res" / "summary.json"));
}

TEST_F(Cli, NegativeSpacingIsBadInputNamingKeyAndLine) {
  const Result r = talus("check " + bad("negative_spacing.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("negative_spacing.toml:10:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'joint_set[0].spacing'"), std::string::npos) << r.err;
}

TEST_F(Cli, FrictionAngleOf90IsBadInputNamingKeyAndLine) {
  const Result r = talus("check " + bad("friction_90.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("friction_90.toml:12:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'joint_set[0].friction_angle'"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownKeyInArrayOfTablesNamesElementAndLine) {
  const Result r = talus("check " + bad("unknown_joint_set_key.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown_joint_set_key.toml:15:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'joint_set[1].dip_dir'"), std::string::npos) << r.err;
}

TEST_F(Cli, DefaultCaseRunsAndWritesResults) {
  const Result r = talus("run " TALUS_SOURCE_DIR "/cases/default.toml --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path out = dir_ / "out" / "default";  // default --out is out/<case name>
  EXPECT_NE(r.out.find("results in out/default/"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["stages"], nlohmann::json::array({"cut", "mechanics"}));
  EXPECT_GT(j["blocks"]["count"].get<int>(), 27);  // three joint sets through a 20 m cube: many blocks
  // The cut mass relaxes under gravity to the case's ratios (1e-5 max, 1e-6 mean), and the energy balance
  // closes. balance_error is relative: measured 2.2e-3 at the case's step and 6.1e-4 at half of it, so it
  // is the time integration's (second order); bound 5e-3. It closes because the ledger books the energy
  // the contact geometry moves in and out of the springs without work (contact_geometry, -29.4 J of the
  // 2,099 J of gravity work here: areas re-measured as blocks move, polygon vertices that appear or vanish
  // loaded); without that term the error was -1.2e-2 (docs/engine.md, "Energy").
  const auto& m = j["mechanics"];
  EXPECT_TRUE(m["converged"].get<bool>());
  EXPECT_LE(m["unbalanced_ratio_max"].get<double>(), 1e-5);
  EXPECT_LE(m["unbalanced_ratio_mean"].get<double>(), 1e-6);
  EXPECT_LT(std::abs(m["energy"]["balance_error"].get<double>()), 5e-3);
  EXPECT_LT(m["energy"]["contact_geometry"].get<double>(), 0.0);
  // Cutting conserves volume: the blocks fill the 20 m cube (8000 m^3). The cutter works to a relative
  // tolerance of ~1e-9 of the domain size, so 1e-6 relative is a safe bound.
  EXPECT_NEAR(j["blocks"]["volume_total"].get<double>(), 8000.0, 8000.0 * 1e-6);
  EXPECT_LE(j["blocks"]["volume_min"].get<double>(), j["blocks"]["volume_max"].get<double>());
  EXPECT_TRUE(j["timing"].contains("cut_s"));
  EXPECT_TRUE(fs::exists(out / "results.xdmf"));
  // Independent check of the summary: the volumes in results.h5 (from each block's own mass
  // properties) add up to the same total and their count matches.
  auto h5 = talus::io::h5::File::open(out / "results.h5");
  const auto vol = h5.read_doubles("blocks/volume");
  EXPECT_EQ(vol.size(), j["blocks"]["count"].get<std::size_t>());
  double sum = 0;
  for (double v : vol) sum += v;
  EXPECT_NEAR(sum, 8000.0, 8000.0 * 1e-6);
  EXPECT_EQ(h5.attribute_string("case"), "default");
  EXPECT_EQ(r.err, "");  // --quiet: nothing on stderr
}

// The default mass with the cross joints made persistent (no rock bridges). Until the contact polygon's area
// weights were made independent of the vertex order (docs/contact.md, "Area weights"), a face contact whose
// polygon gained or lost a vertex within the clipping tolerance moved its resultant for one step, and this
// relaxation kicked itself into a limit cycle (unbalanced ratio 1.4e-3 after 200,000 steps). It now
// converges in 4,050 steps; the step limit 20,000 keeps a failure short.
TEST_F(Cli, DefaultMassWithPersistentJointsRelaxes) {
  const Result r = talus("run " TALUS_SOURCE_DIR
                         "/cases/default.toml --quiet --out p --set joint_set[2].persistence=1 "
                         "--set mechanics.max_steps=20000");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir_ / "p" / "summary.json"));
  const auto& m = j["mechanics"];
  EXPECT_TRUE(m["converged"].get<bool>()) << m["unbalanced_ratio_max"];
  // Relative balance error, measured -6.5e-3 at this step and at half of it: not the time integration.
  // Likely the common-plane normal (a block sliding off an edge while tilted by 2e-5 rad, 0.017 J of
  // 0.084 J, docs/engine.md, "Energy"): every sub-contact's force is along the one contact normal, not
  // along the normal of the face its vertex penetrates. Bound 1e-2.
  EXPECT_LT(std::abs(m["energy"]["balance_error"].get<double>()), 1e-2);
}

// The incremental contact update (geometry_update_distance > 0) is not verified on masses with bonded rock
// bridges (docs/engine.md, "Limitation: masses with rock bridges"): a run that asks for it is warned.
TEST_F(Cli, GeometryUpdateDistanceOnRockBridgesIsWarned) {
  const Result r = talus("run " TALUS_SOURCE_DIR
                         "/cases/default.toml --quiet --out w --set mechanics.max_steps=5 "
                         "--set mechanics.geometry_update_distance=0.001");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir_ / "w" / "summary.json"));
  ASSERT_TRUE(j.contains("warnings"));
  const std::string w = j["warnings"].dump();
  EXPECT_NE(w.find("geometry_update_distance = 0.001 m"), std::string::npos) << w;
  EXPECT_NE(w.find("rock bridges"), std::string::npos) << w;
  // The default (d = 0) and persistent joints are not warned about.
  const Result q = talus("run " TALUS_SOURCE_DIR
                         "/cases/default.toml --quiet --out q --set mechanics.max_steps=5 "
                         "--set mechanics.geometry_update_distance=0.001 --set joint_set[2].persistence=1");
  ASSERT_EQ(q.code, 0) << q.err;
  const auto k = nlohmann::json::parse(slurp(dir_ / "q" / "summary.json"));
  EXPECT_EQ(k["warnings"].dump().find("rock bridges"), std::string::npos) << k["warnings"];
}

TEST_F(Cli, SetOverridesKeyInsideArrayOfTables) {
  // Halving the spacing of every set gives more blocks; the override is echoed in the summary.
  const std::string c = TALUS_SOURCE_DIR "/cases/default.toml";
  ASSERT_EQ(talus("cut " + c + " --quiet --out a").code, 0);
  const Result r = talus("cut " + c + " --quiet --out b --set joint_set[0].spacing=2 --set joint_set[1].spacing=2.5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = nlohmann::json::parse(slurp(dir_ / "a" / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(dir_ / "b" / "summary.json"));
  EXPECT_EQ(b["case"]["joint_set"][0]["spacing"], 2);
  EXPECT_EQ(b["case"]["joint_set"][1]["spacing"], 2.5);
  EXPECT_EQ(a["case"]["joint_set"][0]["spacing"], 4.0);
  EXPECT_GT(b["blocks"]["count"].get<int>(), a["blocks"]["count"].get<int>());
  const Result bad = talus("check " + c + " --set joint_set[0].spacing=-1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--set: key 'joint_set[0].spacing'"), std::string::npos) << bad.err;
}

// A time step 45x the stable one (the automatic estimate is 2.2e-4 s for this block): the engine's
// energy check must stop the run with exit 3, name the block and suggest a step, and summary.json must
// record the failure.
TEST_F(Cli, UnstableTimeStepIsExitThreeNamingTheBlock) {
  const std::string c = std::string(TALUS_SOURCE_DIR) + "/cases/verification/inclined_block.toml";
  const Result r = talus("run '" + c + "' --out out --quiet --set mechanics.dt=0.01");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("inclined_block.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unstable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("block 'cube'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("suggested time step"), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(slurp(dir_ / "out/summary.json"));
  EXPECT_EQ(s["status"], "numerical_failure");
}
