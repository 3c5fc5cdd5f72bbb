/// `talus`: command-line entry point. Parses the command line (CLI11), loads the case, runs its stages,
/// writes summary.json (also on failure) and maps errors to exit codes:
/// 0 ok, 2 bad input (InputError), 3 numerical failure (NumericalError), 1 anything else, and
/// 130 / 143 for a run stopped by SIGINT / SIGTERM (128 + signal number) after its final checkpoint.
/// Under mpirun (TALUS_MPI builds) every rank loads the case and cuts its share; the later stages run on
/// rank 0; only rank 0 prints and writes files; a failure on any rank ends every rank with its exit code
/// (core/comm.hpp, docs/performance/distributed.md).
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/stage.hpp"
#ifdef TALUS_MPI
#include "mpi/comm.hpp"
#endif
#include "blocks/library_versions.hpp"
#include "contact/library_versions.hpp"
#include "core/library_version.hpp"
#include "core/version.hpp"
#include "io/library_versions.hpp"
#include "io/summary.hpp"

namespace fs = std::filesystem;
using namespace talus;

namespace {

constexpr int kExitOk = 0, kExitError = 1, kExitBadInput = 2, kExitNumerical = 3;

struct Options {
  std::string case_path;
  std::string out;                ///< results folder; default out/<case name>
  std::vector<std::string> sets;  ///< --set key.path=value, in order
  int threads = 0;                ///< 0 = OpenMP default
  bool quiet = false;
  std::string json;                   ///< summary.json path; default <out>/summary.json
  std::int64_t checkpoint_every = 0;  ///< --checkpoint-every N (mechanics steps; 0 = none)
  std::string checkpoint;             ///< --checkpoint FILE; default <out>/checkpoint.h5
  std::string restart;                ///< --restart FILE
  bool clean = false;                 ///< --clean: remove the results folder's files this run did not write
};

/// The regular files of a folder with their modification times (what a run found there before it started).
std::map<std::string, fs::file_time_type> folder_files(const fs::path& dir) {
  std::map<std::string, fs::file_time_type> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() != ".tmp") out[e.path().filename().string()] = e.last_write_time();
  return out;
}

/// A file a Talus run writes into its results folder (by extension), which --clean may remove.
bool talus_output(const fs::path& p) {
  for (const char* ext : {".h5", ".xdmf", ".json", ".csv", ".png", ".dat", ".gp", ".log"})
    if (p.extension() == ext) return true;
  return false;
}

// SIGINT / SIGTERM only raise this flag (an atomic store is async-signal-safe); the mechanics step loop
// polls it, writes a final checkpoint and stops, and execute() finishes the summary as usual.
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int signo) {
  g_signal = signo;
  g_stop.store(true);
}

/// Installs the handlers. SA_RESETHAND makes a second signal act as usual (terminate at once), which
/// still leaves every file already written intact, since all of them are written atomically.
void install_stop_handlers() {
  struct sigaction sa = {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;  // SA_RESTART: interrupted file writes resume
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string version_text() {
  std::vector<LibraryVersion> libraries = core_library_versions();
  for (const auto& layer : {blocks::library_versions(), contact::library_versions(), io::library_versions()})
    libraries.insert(libraries.end(), layer.begin(), layer.end());
  libraries.push_back({"CLI11", CLI11_VERSION});
#ifdef _OPENMP
  libraries.push_back({"OpenMP", std::to_string(_OPENMP)});
#endif
  std::ostringstream s;
  s << "Talus " << kVersion;
  for (const LibraryVersion& l : libraries) {
    s << "\n  " << l.name << std::string(l.name.size() < 14 ? 14 - l.name.size() : 1, ' ') << l.version;
  }
  return s.str();  // CLI11 adds the final newline
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// An error raised by library code without the case file (e.g. the stage registry) gets it prepended.
std::string located(const std::string& what, const std::string& file, const std::string& error_file) {
  return error_file.empty() ? file + ": " + what : what;
}

/// The stages a command runs. `run` runs the case's stages; a single-stage command runs that stage,
/// preceded by "cut" when the case cuts blocks, because every later stage works on the blocks ("flow" only
/// when the case lists "cut" among its stages: it needs the fractures, not the blocks).
std::vector<std::string> stages_for(const std::string& command, const io::Case& c) {
  if (command == "run" || command == "check") return c.stages;
  std::vector<std::string> s;
  const bool cuts =
      std::find(c.stages.begin(), c.stages.end(), "cut") != c.stages.end() || c.resolved.contains("domain");
  const bool lists_cut = std::find(c.stages.begin(), c.stages.end(), "cut") != c.stages.end();
  if (command != "cut" && cuts && (command != "flow" || lists_cut)) s.push_back("cut");
  s.push_back(command);
  return s;
}

int exit_code(io::RunStatus status, bool interrupted) {
  if (interrupted && status == io::RunStatus::Ok) return 128 + (g_signal == SIGINT ? SIGINT : SIGTERM);
  switch (status) {
    case io::RunStatus::Ok: return kExitOk;
    case io::RunStatus::BadInput: return kExitBadInput;
    case io::RunStatus::NumericalFailure: return kExitNumerical;
    case io::RunStatus::Error: return kExitError;
  }
  return kExitError;
}

/// The failing-rank tests (tests/mpi): TALUS_FAIL_RANK=R with TALUS_FAIL_STAGE=NAME makes rank R fail at
/// the start of stage NAME (only in a run on ranks).
void fail_if_injected(const Comm& comm, const std::string& stage) {
  if (comm.size() == 1) return;
  const char* r = std::getenv("TALUS_FAIL_RANK");
  const char* s = std::getenv("TALUS_FAIL_STAGE");
  if (r && s && std::atoi(r) == comm.rank() && stage == s)
    throw NumericalError("failure injected on rank " + std::to_string(comm.rank()) + " at the start of stage '" +
                         stage + "' (TALUS_FAIL_RANK, TALUS_FAIL_STAGE)");
}

/// The `parallel` summary key of a run on ranks, and the warning that its later stages use one rank.
void report_ranks(const Comm& comm, const std::vector<std::string>& stages, nlohmann::json& summary) {
  if (comm.size() == 1) return;
  nlohmann::json& p = summary["parallel"];
  p["ranks"] = comm.size();
  p["mpi"] = comm.describe();
  std::vector<std::string> every, root;
  for (const auto& s : stages) (app::runs_on_every_rank(s) ? every : root).push_back(s);
  p["stages_on_every_rank"] = every;
  p["stages_on_rank_0"] = root;
  if (!root.empty())
    summary["warnings"].push_back("stages " + join(root) +
                                  " run on rank 0 alone (the engine is not distributed yet); " +
                                  std::to_string(comm.size() - 1) + " ranks wait for them");
}

int execute(const std::string& command, const Options& o, const Comm& comm, int local_ranks) {
  const bool root = comm.root();
  nlohmann::json summary = nlohmann::json::object();
  summary["talus_version"] = kVersion;
  summary["command"] = command;
  StageTimes times;
  Stopwatch total;
  io::RunStatus status = io::RunStatus::Ok;
  std::string message;
  std::optional<io::Case> kase;
  fs::path out_dir = o.out.empty() ? fs::path("out") / fs::path(o.case_path).stem() : fs::path(o.out);
  const bool check = command == "check";
  bool interrupted = false;  // a stop signal arrived; the run checkpointed and stopped early
  bool write_summary = root && (!check || !o.json.empty());
  std::size_t warnings_printed = 0;                  // warnings a stage printed at once (app::warn_now)
  std::map<std::string, fs::file_time_type> before;  // the results folder's files before the run

  try {
    {
      ScopedStage t(times, "load");
      comm.collectively([&] { kase = io::load_case(o.case_path, o.sets); });
    }
    summary["case"] = io::toml_to_json(kase->resolved);
    if (o.out.empty()) out_dir = fs::path("out") / kase->name;
    const std::vector<std::string> stages = stages_for(command, *kase);
    for (const auto& s : stages) (void)app::find_stage(s);  // unknown names fail before anything runs
    summary["stages"] = stages;
    if (check) {
      if (root)
        std::cout << "ok: " << o.case_path << " is a valid case '" << kase->name << "' (stages: " << join(stages)
                  << ")\n";
    } else {
#ifdef _OPENMP
      if (o.threads > 0) omp_set_num_threads(o.threads);
      // Ranks on one machine share its cores: by default each takes its part of them.
      if (o.threads == 0 && local_ranks > 1) omp_set_num_threads(std::max(1, omp_get_num_procs() / local_ranks));
      const int threads = omp_get_max_threads();
#else
      const int threads = 1;
#endif
      summary["threads"] = threads;
      report_ranks(comm, stages, summary);
      if (root) {
        fs::create_directories(out_dir);
        before = folder_files(out_dir);
      }
      app::Progress progress(o.quiet || !root, ::isatty(STDERR_FILENO) == 1);
      app::RunContext ctx{*kase, out_dir, summary, times, progress, threads, std::nullopt, std::nullopt};
      ctx.comm = &comm;
      const bool mechanics = std::find(stages.begin(), stages.end(), "mechanics") != stages.end();
      // A stress study of [flow.coupling] relaxes in the flow stage and checkpoints after every state.
      const bool study = kase->flow.coupling.present && !kase->flow.coupling.states.empty() &&
          std::find(stages.begin(), stages.end(), "flow") != stages.end();
      if ((!o.restart.empty() && !mechanics && !study) || (o.checkpoint_every > 0 && !mechanics))
        throw InputError(o.case_path, 0, "stages",
                         std::string(o.restart.empty() ? "--checkpoint-every" : "--restart") +
                             " needs a 'mechanics' stage" +
                             (o.restart.empty() ? "" : " or a [flow.coupling] stress study") +
                             ", and the case runs: " + join(stages));
      ctx.checkpoint_every = o.checkpoint_every;
      ctx.checkpoint_path = o.checkpoint.empty() ? out_dir / "checkpoint.h5" : fs::path(o.checkpoint);
      ctx.restart_from = o.restart;
      ctx.stop = &g_stop;
      ctx.warnings_printed = &warnings_printed;
      for (const auto& name : stages) {
        if (g_stop.load() && !(name == "mechanics" || (name == "cut" && mechanics))) break;
        const app::StageFunction f = app::find_stage(name);
        ScopedStage t(times, name);
        comm.collectively([&] {
          fail_if_injected(comm, name);
          if (root || app::runs_on_every_rank(name)) f(ctx);
        });
      }
      interrupted = g_stop.load();
    }
  } catch (const InputError& e) {
    status = io::RunStatus::BadInput;
    message = located(e.what(), o.case_path, e.file());
  } catch (const NumericalError& e) {
    status = io::RunStatus::NumericalFailure;
    message = located(e.what(), o.case_path, "");
  } catch (const std::exception& e) {
    status = io::RunStatus::Error;
    message = e.what();
  }

  summary["status"] = interrupted && status == io::RunStatus::Ok ? "interrupted" : io::status_name(status);
  if (interrupted) summary["signal"] = g_signal == SIGINT ? "SIGINT" : "SIGTERM";
  if (!message.empty()) summary["error"] = message;
  nlohmann::json timing = nlohmann::json::object();
  for (const auto& [name, s] : times.seconds()) timing[name + "_s"] = s;
  timing["total_s"] = total.seconds();
  summary["timing"] = timing;

  const fs::path json_path = o.json.empty() ? out_dir / "summary.json" : fs::path(o.json);
  if (write_summary) {
    try {
      if (json_path.has_parent_path()) fs::create_directories(json_path.parent_path());
      io::write_json_atomic(json_path, summary);
    } catch (const std::exception& e) {
      std::cerr << "talus: error: cannot write " << json_path.string() << ": " << e.what() << "\n";
      if (status == io::RunStatus::Ok) status = io::RunStatus::Error;
      write_summary = false;
    }
  }

  if (!root) return exit_code(status, interrupted);
  // Each message in one write: under mpirun, stdout and stderr are forwarded separately, and a line
  // written in pieces could be split by a line of the other stream.
  const auto say = [](const std::string& line) { std::cerr << line + "\n" << std::flush; };
  switch (status) {
    case io::RunStatus::Ok: break;
    case io::RunStatus::BadInput: say("talus: bad input: " + message); break;
    case io::RunStatus::NumericalFailure: say("talus: numerical failure: " + message); break;
    case io::RunStatus::Error: say("talus: error: " + message); break;
  }
  if (summary.contains("warnings"))
    for (std::size_t k = warnings_printed; k < summary["warnings"].size(); ++k)
      say("talus: warning: " + summary["warnings"][k].get<std::string>());
  if (interrupted && status == io::RunStatus::Ok) {
    const std::string file =
        summary.contains("checkpoint") ? summary["checkpoint"]["file"].get<std::string>() : std::string("<checkpoint>");
    std::cerr << "talus: interrupted by " << (g_signal == SIGINT ? "SIGINT" : "SIGTERM") << "; continue with --restart "
              << file << "\n";
  }
  if (!check && status == io::RunStatus::Ok) {
    // What this run wrote (new, or rewritten since it started), and what an earlier run left there.
    std::vector<std::string> written, stale;
    for (const auto& [name, time] : folder_files(out_dir)) {
      const auto it = before.find(name);
      const bool old = it != before.end() && it->second == time;
      std::error_code ec;
      if (old && !o.restart.empty() && fs::equivalent(out_dir / name, o.restart, ec)) continue;  // read, not stale
      (old ? stale : written).push_back(name);
    }
    std::cout << "results in " << out_dir.string() << "/: " << join(written) << "\n";
    if (!stale.empty()) {
      if (o.clean) {
        std::vector<std::string> removed;
        for (const std::string& name : stale)
          if (talus_output(name) && fs::remove(out_dir / name)) removed.push_back(name);
        if (!removed.empty()) std::cout << "removed older files (--clean): " << join(removed) << "\n";
      } else {
        std::cout << "older files in " << out_dir.string() << "/ not written by this run: " << join(stale)
                  << " (--clean removes them)\n";
      }
    }
    if (std::find(written.begin(), written.end(), "results.xdmf") != written.end())
      std::cout << "open " << (out_dir / "results.xdmf").string() << " in ParaView to see the blocks\n";
  }
  if (write_summary && (!check || status != io::RunStatus::Ok)) std::cout << "summary: " << json_path.string() << "\n";

  return exit_code(status, interrupted);
}

void add_common_options(CLI::App* sub, Options& o, bool runs) {
  sub->add_option("CASE", o.case_path, "case file (TOML)")->required();
  sub->add_option("--set", o.sets, "override a case key: key.path=value (TOML value; repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  sub->add_option("--json", o.json, "where summary.json goes (default DIR/summary.json)")->type_name("PATH");
  if (runs) {
    sub->add_option("--out", o.out, "results folder (default out/<case name>)")->type_name("DIR");
    sub->add_option("--threads", o.threads, "OpenMP threads (default: all cores or OMP_NUM_THREADS)")
        ->check(CLI::Range(1, 4096));
    sub->add_flag("--quiet", o.quiet, "no progress output");
    sub->add_option("--checkpoint-every", o.checkpoint_every,
                    "write a checkpoint every N mechanics steps (SIGINT/SIGTERM always write one)")
        ->type_name("N")
        ->check(CLI::PositiveNumber);
    sub->add_option("--checkpoint", o.checkpoint, "checkpoint file (default DIR/checkpoint.h5)")->type_name("FILE");
    sub->add_option("--restart", o.restart, "continue the mechanics run saved in this checkpoint")->type_name("FILE");
    sub->add_flag(
        "--clean", o.clean,
        "remove the results folder's Talus files (.h5, .xdmf, .json, .csv, .png, ...) this run did not write");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Talus: 3D discrete element analysis of fractured rock masses", "talus"};
  cli.set_version_flag("--version", version_text(), "print the versions of Talus and its dependencies");
  cli.require_subcommand(1);
  Options o;
  std::string command;
  struct Command {
    const char* name;
    const char* help;
  };
  const Command commands[] = {
      {"run", "run the stages the case declares"},
      {"check", "validate the case without running it"},
      {"cut", "cut the domain into blocks (stage 'cut')"},
      {"keyblock", "key-block analysis of the cut blocks (stages 'cut', 'keyblock')"},
      {"mechanics", "mechanical DEM simulation (stages 'cut' if the case cuts blocks, 'mechanics')"},
      {"flow", "steady flow through the fracture network and its permeability tensor (stage 'flow')"},
  };
  for (const auto& c : commands) {
    CLI::App* sub = cli.add_subcommand(c.name, c.help);
    add_common_options(sub, o, std::string(c.name) != "check");
    sub->callback([&command, name = std::string(c.name)] { command = name; });
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    cli.exit(e);  // prints the message and usage hint on stderr
    return kExitBadInput;
  }
  if (command != "check") install_stop_handlers();
#ifdef TALUS_MPI
  mpi::Environment mpi_env(argc, argv);
  const int rc = execute(command, o, mpi_env.comm(), mpi_env.local_ranks());
  // No rank leaves before rank 0 has written summary.json: mpirun ends the job when a rank exits non-zero.
  try {
    mpi_env.comm().barrier();
  } catch (const std::exception&) {}
  return rc;
#else
  return execute(command, o, serial_comm(), 1);
#endif
}
