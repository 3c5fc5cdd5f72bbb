// Checkpoint and restart through the `talus` executable (docs/reliability.md):
//  - a run restarted from its mid-run checkpoint ends with the same summary.json (timing keys excluded),
//    the same mechanics_history.csv (byte for byte) and the same results.h5 datasets as an
//    uninterrupted run: the numbers are compared bitwise, not to a tolerance;
//  - SIGTERM / SIGINT stop a run with exit code 143 / 130 after a final checkpoint, leaving summary.json,
//    mechanics_history.csv and results.h5 readable, and the restart from that checkpoint matches too;
//  - a truncated, non-HDF5, damaged, other-case or other-version checkpoint is bad input (exit 2)
//    naming the file.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fcntl.h>

#include <filesystem>
#include <functional>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/version.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5.hpp"
#include "support/run_talus.hpp"

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;
using talus::testing::run_talus;
using talus::testing::slurp;

namespace {

/// A 6 m cube cut into 27 blocks by three slightly inclined joint sets; the blocks on the bottom and the
/// sides are fixed, the top-centre and the centre block are free, so the top block settles with friction
/// and slip on inclined joints. `steps` relaxation steps, snapshots every 50. The ratios 1e-11 are a few
/// times the round-off floor of this mass (3e-12): it converges after about 800 steps (ratios of 1e-12,
/// at the floor itself, converge or run to the step limit depending on the last bits of the round-off).
std::string small_case(int steps) {
  return "seed = 7\n"
         "[case]\nname = \"ckpt\"\nstages = [\"cut\", \"mechanics\"]\n"
         "[domain]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [6.0, 6.0, 6.0]\n"
         "[[joint_set]]\ndip = 12.0\ndip_direction = 90.0\nspacing = 2.0\norigin = [3.0, 3.0, 3.0]\n"
         "[[joint_set]]\ndip = 88.0\ndip_direction = 90.0\nspacing = 2.0\norigin = [3.0, 3.0, 3.0]\n"
         "[[joint_set]]\ndip = 88.0\ndip_direction = 0.0\nspacing = 2.0\norigin = [3.0, 3.0, 3.0]\n"
         "[joint]\nnormal_stiffness = 1e9\nshear_stiffness = 1e9\nfriction_angle = 10.0\n"
         "[mechanics]\nmode = \"relax\"\nmax_steps = " +
      std::to_string(steps) +
      "\nratio_max = 1e-11\nratio_mean = 1e-11\nhistory_interval = 10\nsnapshot_interval = 50\n"
      "contact_damping = 0.1\ninitialisation = \"none\"\n";  // gravity at once: the joints slip from the start
}

/// summary.json without what legitimately differs between runs: wall times, the thread count and the
/// checkpoint / restart bookkeeping.
json comparable(json j) {
  j.erase("timing");
  j.erase("threads");
  j.erase("checkpoint");
  j.erase("restart");
  if (j.contains("mechanics")) j["mechanics"].erase("stage_times");
  return j;
}

/// Every dataset of results.h5 (path -> values), to compare two files' contents bitwise.
void collect(const talus::io::h5::Group& g, const std::string& prefix,
             std::map<std::string, std::vector<double>>& out) {
  for (const std::string& name : g.members()) {
    try {
      out[prefix + name] = g.read_doubles(name);
    } catch (const std::exception&) {
      collect(g.open_group(name), prefix + name + "/", out);
    }
  }
}
std::map<std::string, std::vector<double>> datasets(const fs::path& h5) {
  std::map<std::string, std::vector<double>> out;
  collect(talus::io::h5::File::open(h5), "", out);
  return out;
}

class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = talus::testing::fresh_dir(std::string("ckpt_") +
                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }
  talus::testing::CliResult talus(const std::string& args) { return run_talus(dir_, TALUS_EXE, args, 120); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  json summary(const std::string& out) { return json::parse(slurp(dir_ / out / "summary.json")); }
  /// Asserts that the results in `a` and `b` are the same run.
  void expect_same_results(const std::string& a, const std::string& b) {
    const json diff = json::diff(comparable(summary(a)), comparable(summary(b)));
    json first = json::array();  // the first few differences are enough to see what went wrong
    for (std::size_t k = 0; k < diff.size() && k < 5; ++k) first.push_back(diff[k]);
    EXPECT_TRUE(diff.empty()) << "summary.json of " << a << " and " << b << " differ in " << diff.size()
                              << " values, first: " << first.dump();
    EXPECT_EQ(slurp(dir_ / a / "mechanics_history.csv"), slurp(dir_ / b / "mechanics_history.csv"));
    ASSERT_EQ(fs::exists(dir_ / a / "results.h5"), fs::exists(dir_ / b / "results.h5"));
    if (!fs::exists(dir_ / a / "results.h5")) return;  // [[block]] cases write no results.h5
    const auto da = datasets(dir_ / a / "results.h5"), db = datasets(dir_ / b / "results.h5");
    EXPECT_GT(da.size(), 10u);
    EXPECT_TRUE(da == db) << "results.h5 of " << a << " and " << b << " differ";
  }
  /// `talus <run>` straight, with --checkpoint-every `every`, and restarted from that checkpoint: all three
  /// agree, and the checkpoint is at step `at`.
  void expect_restart_matches(const std::string& run, int every, std::int64_t at) {
    auto r = talus(run + " --quiet --threads 1 --out straight");
    ASSERT_EQ(r.code, 0) << r.err;
    r = talus(run + " --quiet --threads 1 --out ckpt --checkpoint-every " + std::to_string(every));
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(summary("ckpt")["checkpoint"]["last_step"], at);
    ASSERT_LT(at, summary("straight")["mechanics"]["steps"].get<std::int64_t>());
    r = talus(run + " --quiet --threads 1 --out restarted --restart ckpt/checkpoint.h5");
    ASSERT_EQ(r.code, 0) << r.err;
    expect_same_results("straight", "ckpt");
    expect_same_results("straight", "restarted");
  }
  fs::path dir_;
};

TEST_F(Checkpoint, RestartFromMidRunCheckpointMatchesUninterruptedRun) {
  write("case.toml", small_case(150));
  auto r = talus("run case.toml --quiet --threads 1 --out straight");
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = summary("straight");
  ASSERT_EQ(s["mechanics"]["steps"], 150);
  ASSERT_GT(s["mechanics"]["max_displacement"].get<double>(), 0.0);  // something moves
  ASSERT_GT(s["mechanics"]["contacts"]["sub_contacts"].get<int>(), 0);
  ASSERT_GT(s["mechanics"]["energy"]["friction"].get<double>(), 0.0);  // slip: the history matters

  // Checkpointing does not perturb the run; the last checkpoint is at step 100 of 150.
  r = talus("run case.toml --quiet --threads 1 --out ckpt --checkpoint-every 100");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_results("straight", "ckpt");
  const json c = summary("ckpt");
  EXPECT_EQ(c["checkpoint"]["last_step"], 100);
  EXPECT_EQ(c["checkpoint"]["written"], 1);
  const talus::io::Checkpoint cp = talus::io::read_checkpoint(dir_ / "ckpt" / "checkpoint.h5");
  EXPECT_EQ(cp.world.steps, 100);
  EXPECT_EQ(cp.talus_version, talus::kVersion);
  EXPECT_EQ(cp.snapshots.size(), 3u);  // steps 0, 50, 100

  // The restart runs on two threads: the results do not depend on the thread count either.
  r = talus("run case.toml --quiet --threads 2 --out restarted --restart ckpt/checkpoint.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_results("straight", "restarted");
  EXPECT_EQ(summary("restarted")["restart"]["step"], 100);
}

// The [[block]] path (no cut, no results.h5) in dynamic mode through `talus mechanics`: a cube sliding
// on a 30 deg plate for 1 s (4558 steps), restarted from step 3000.
TEST_F(Checkpoint, DynamicBlockCaseThroughMechanicsCommandRestartsExactly) {
  expect_restart_matches("mechanics " TALUS_SOURCE_DIR "/cases/verification/inclined_block.toml", 3000, 3000);
  EXPECT_EQ(summary("restarted")["mechanics"]["stop_reason"], "time reached");
  EXPECT_GT(summary("restarted")["mechanics"]["energy"]["friction"].get<double>(), 0.0);
}

// Relaxation with density scaling: the scaled inertial masses and the time step come from the checkpoint
// (scaling them again or re-estimating the step would change the run).
TEST_F(Checkpoint, DensityScaledRelaxationRestartsExactly) {
  write("case.toml", small_case(150));
  // dt = 3 x the automatic step: density scaling must raise the inertia of every free block.
  expect_restart_matches("run case.toml --set mechanics.density_scaling=true --set mechanics.dt=6e-4", 60, 120);
}

// Mass scaling: the added mass (world/gravity_mass) and the step come from the checkpoint.
TEST_F(Checkpoint, MassScaledDynamicRunRestartsExactly) {
  expect_restart_matches("mechanics " TALUS_SOURCE_DIR
                         "/cases/verification/inclined_block.toml --set 'mechanics.mass_scaling=\"added_mass\"'",
                         3000, 3000);
  EXPECT_EQ(summary("restarted")["mechanics"]["mass_scaling"]["blocks_scaled"], 1);
}

// Elastic-first relaxation restarted from a checkpoint inside its elastic phase (step 260; the phase ends at its
// step limit, 300): the restart lifts the joints' strength again, gives it back at step 300 as the straight run
// does, and ends identically at step 500 (the joints slip after the switch: FS 1.003).
TEST_F(Checkpoint, ElasticFirstRestartsInsideTheElasticPhaseExactly) {
  expect_restart_matches("run " TALUS_SOURCE_DIR
                         "/cases/verification/incline_near_limit.toml --set mechanics.elastic_max_steps=300 --set "
                         "mechanics.max_steps=500 --set mechanics.ratio_max=1e-12 --set mechanics.ratio_mean=1e-12",
                         260, 260);
  const json s = summary("restarted");
  EXPECT_EQ(s["mechanics"]["initialisation"]["elastic_steps"], 300);
  EXPECT_FALSE(s["mechanics"]["initialisation"]["elastic_converged"].get<bool>());
}

/// Starts `talus args` in dir_ as a child process and returns its pid.
pid_t spawn(const fs::path& dir, const std::vector<std::string>& args) {
  std::vector<std::string> argv{TALUS_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> p;
  for (auto& a : argv) p.push_back(a.data());
  p.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (dir / "child_stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir / "child_stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, TALUS_EXE, &fa, nullptr, p.data(), environ);
  fs::current_path(cwd);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

class StopSignal : public Checkpoint, public ::testing::WithParamInterface<int> {};

TEST_P(StopSignal, WritesFinalCheckpointExitsCleanlyAndRestartMatches) {
  const int signo = GetParam();
  // Relaxation stops (converges) after about 800 steps; the signal follows the first checkpoint (step 20).
  constexpr int kSteps = 20000;
  write("case.toml", small_case(kSteps));
  const pid_t pid =
      spawn(dir_, {"run", "case.toml", "--quiet", "--out", "stopped", "--threads", "1", "--checkpoint-every", "20"});
  ASSERT_GT(pid, 0);
  const fs::path ckpt = dir_ / "stopped" / "checkpoint.h5";
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(ckpt) && std::chrono::steady_clock::now() - start < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(fs::exists(ckpt)) << slurp(dir_ / "child_stderr.txt");
  ASSERT_EQ(::kill(pid, signo), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 128 + signo) << slurp(dir_ / "child_stderr.txt");
  EXPECT_NE(slurp(dir_ / "child_stderr.txt").find("--restart"), std::string::npos);

  // Everything saved is intact and says the run was interrupted.
  const json s = summary("stopped");
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_EQ(s["signal"], signo == SIGINT ? "SIGINT" : "SIGTERM");
  EXPECT_EQ(s["mechanics"]["stop_reason"], "interrupted");
  const std::int64_t stopped_at = s["mechanics"]["steps"].get<std::int64_t>();
  EXPECT_GT(stopped_at, 0);
  ASSERT_NE(s["mechanics"]["stop_reason"], "converged") << "the run finished before the signal";
  const talus::io::Checkpoint cp = talus::io::read_checkpoint(ckpt);
  EXPECT_EQ(cp.world.steps, stopped_at);  // the final checkpoint is the state the run stopped at
  EXPECT_EQ(s["checkpoint"]["last_step"], stopped_at);
  EXPECT_FALSE(fs::exists(dir_ / "stopped" / "checkpoint.h5.tmp"));
  EXPECT_GT(talus::io::h5::File::open(dir_ / "stopped" / "results.h5").attribute_int("snapshot_count"), 0);
  EXPECT_NE(slurp(dir_ / "stopped" / "mechanics_history.csv").find("step,"), std::string::npos);

  // Restarting completes and equals the uninterrupted run (SIGTERM only: the two signals take the same
  // path after the handler, and the full comparison costs two more runs).
  if (signo != SIGTERM) return;
  auto r = talus("run case.toml --quiet --threads 1 --out restarted --restart stopped/checkpoint.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  r = talus("run case.toml --quiet --threads 1 --out straight");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(summary("straight")["mechanics"]["steps"].get<std::int64_t>(), stopped_at);
  expect_same_results("straight", "restarted");
}

INSTANTIATE_TEST_SUITE_P(Signals, StopSignal, ::testing::Values(SIGTERM, SIGINT),
                         [](const auto& info) { return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM"); });

class BadCheckpoint : public Checkpoint {
 protected:
  /// One good checkpoint (60 steps, checkpoint at 40) for the whole suite, copied into each test's folder.
  static void SetUpTestSuite() {
    source_ = talus::testing::fresh_dir("ckpt_bad_source");
    std::ofstream(source_ / "case.toml") << small_case(60);
    const auto r =
        run_talus(source_, TALUS_EXE, "run case.toml --quiet --threads 1 --out good --checkpoint-every 40", 120);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(source_); }
  void SetUp() override {
    Checkpoint::SetUp();
    fs::copy(source_, dir_, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    good_ = slurp(dir_ / "good" / "checkpoint.h5");
    ASSERT_GT(good_.size(), 1000u);
  }
  static inline fs::path source_;
  /// `talus run` restarting from `file`: must be bad input naming the file and containing `what`.
  void expect_refused(const std::string& file, const std::string& what, const std::string& extra = "") {
    const auto r = talus("run case.toml --quiet --threads 1 --out again --restart " + file + extra);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(summary("again")["status"], "bad_input");
  }
  std::string good_;
};

TEST_F(BadCheckpoint, TruncatedFile) {
  write("truncated.h5", good_.substr(0, good_.size() / 2));
  expect_refused("truncated.h5", "not a readable Talus checkpoint");
}

TEST_F(BadCheckpoint, NotHdf5) {
  write("text.h5", "this is not HDF5\n");
  expect_refused("text.h5", "not a readable Talus checkpoint");
}

TEST_F(BadCheckpoint, MissingFile) { expect_refused("nowhere.h5", "no such checkpoint file"); }

TEST_F(BadCheckpoint, MissingDataset) {
  fs::copy_file(dir_ / "good" / "checkpoint.h5", dir_ / "damaged.h5");
  {
    auto f = talus::io::h5::File::open(dir_ / "damaged.h5", true);
    f.remove("world/velocity");
    f.close();
  }
  expect_refused("damaged.h5", "velocity");
}

TEST_F(BadCheckpoint, OtherResultsFileIsNotACheckpoint) { expect_refused("good/results.h5", "not a Talus checkpoint"); }

TEST_F(BadCheckpoint, OtherTalusVersion) {
  fs::copy_file(dir_ / "good" / "checkpoint.h5", dir_ / "old.h5");
  {
    auto f = talus::io::h5::File::open(dir_ / "old.h5", true);
    f.set_attribute("talus_version", "0.0.1");
    f.close();
  }
  expect_refused("old.h5", "written by Talus 0.0.1");
}

TEST_F(BadCheckpoint, OtherCase) {
  expect_refused("good/checkpoint.h5", "different case (first difference at '/joint/friction_angle')",
                 " --set joint.friction_angle=12.0");
}

TEST_F(BadCheckpoint, RestartWithoutMechanicsStage) {
  const auto r = talus("run case.toml --quiet --out again --set 'case.stages=[\"cut\"]' --restart good/checkpoint.h5");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("needs a 'mechanics' stage"), std::string::npos) << r.err;
}

}  // namespace
