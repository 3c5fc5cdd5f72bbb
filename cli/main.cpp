/// `talus`: command-line entry point. Parses the command line (CLI11), loads the case, runs its stages,
/// writes summary.json (also on failure) and maps errors to exit codes:
/// 0 ok, 2 bad input (InputError), 3 numerical failure (NumericalError), 1 anything else, and
/// 130 / 143 for a run stopped by SIGINT / SIGTERM (128 + signal number) after its final checkpoint.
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

int execute(const std::string& command, const Options& o) {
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
  bool write_summary = !check || !o.json.empty();
  std::size_t warnings_printed = 0;                  // warnings a stage printed at once (app::warn_now)
  std::map<std::string, fs::file_time_type> before;  // the results folder's files before the run

  try {
    {
      ScopedStage t(times, "load");
      kase = io::load_case(o.case_path, o.sets);
    }
    summary["case"] = io::toml_to_json(kase->resolved);
    if (o.out.empty()) out_dir = fs::path("out") / kase->name;
    const std::vector<std::string> stages = stages_for(command, *kase);
    for (const auto& s : stages) (void)app::find_stage(s);  // unknown names fail before anything runs
    summary["stages"] = stages;
    if (check) {
      std::cout << "ok: " << o.case_path << " is a valid case '" << kase->name << "' (stages: " << join(stages)
                << ")\n";
    } else {
#ifdef _OPENMP
      if (o.threads > 0) omp_set_num_threads(o.threads);
      const int threads = omp_get_max_threads();
#else
      const int threads = 1;
#endif
      summary["threads"] = threads;
      fs::create_directories(out_dir);
      before = folder_files(out_dir);
      app::Progress progress(o.quiet, ::isatty(STDERR_FILENO) == 1);
      app::RunContext ctx{*kase, out_dir, summary, times, progress, threads, std::nullopt, std::nullopt};
      const bool mechanics = std::find(stages.begin(), stages.end(), "mechanics") != stages.end();
      if ((!o.restart.empty() || o.checkpoint_every > 0) && !mechanics)
        throw InputError(o.case_path, 0, "stages",
                         std::string(o.restart.empty() ? "--checkpoint-every" : "--restart") +
                             " needs a 'mechanics' stage, and the case runs: " + join(stages));
      ctx.checkpoint_every = o.checkpoint_every;
      ctx.checkpoint_path = o.checkpoint.empty() ? out_dir / "checkpoint.h5" : fs::path(o.checkpoint);
      ctx.restart_from = o.restart;
      ctx.stop = &g_stop;
      ctx.warnings_printed = &warnings_printed;
      for (const auto& name : stages) {
        if (g_stop.load() && !(name == "mechanics" || (name == "cut" && mechanics))) break;
        const app::StageFunction f = app::find_stage(name);
        ScopedStage t(times, name);
        f(ctx);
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

  switch (status) {
    case io::RunStatus::Ok: break;
    case io::RunStatus::BadInput: std::cerr << "talus: bad input: " << message << "\n"; break;
    case io::RunStatus::NumericalFailure: std::cerr << "talus: numerical failure: " << message << "\n"; break;
    case io::RunStatus::Error: std::cerr << "talus: error: " << message << "\n"; break;
  }
  if (summary.contains("warnings"))
    for (std::size_t k = warnings_printed; k < summary["warnings"].size(); ++k)
      std::cerr << "talus: warning: " << summary["warnings"][k].get<std::string>() << "\n";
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

  if (interrupted && status == io::RunStatus::Ok) return 128 + (g_signal == SIGINT ? SIGINT : SIGTERM);
  switch (status) {
    case io::RunStatus::Ok: return kExitOk;
    case io::RunStatus::BadInput: return kExitBadInput;
    case io::RunStatus::NumericalFailure: return kExitNumerical;
    case io::RunStatus::Error: return kExitError;
  }
  return kExitError;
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
  return execute(command, o);
}
