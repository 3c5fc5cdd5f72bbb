#pragma once
/// The stages `talus run` executes and the context they share. A stage reads the case and what earlier
/// stages left in the context, adds its keys to the summary, writes its results, and times itself.
/// Stages: "cut" (app/stage_cut.cpp), "keyblock" (app/stage_keyblock.cpp), "mechanics"
/// (app/stage_mechanics.cpp), "flow" (app/stage_flow.cpp). Each stage function throws InputError / NumericalError on failure.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "blocks/model.hpp"
#include "core/comm.hpp"
#include "core/timer.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "io/case.hpp"
#include "io/results.hpp"

namespace talus::flow {
struct FlowRun;
struct FlowSettings;
}  // namespace talus::flow

namespace talus::app {

/// Progress reporting for long stages: a bar on a terminal, periodic lines otherwise, nothing if quiet.
/// (Implemented in app/progress.cpp.) Writes to stderr. On a terminal the bar (step, percentage, rate,
/// ETA) is redrawn at most 10 times a second; otherwise one plain line every 10 s of wall time.
///
///   ctx.progress.begin("mechanics", n_steps);
///   for (...) { ...; ctx.progress.update(step + 1); }
///   ctx.progress.end();
class Progress {
 public:
  Progress(bool quiet, bool is_terminal) : quiet_(quiet), terminal_(is_terminal) {}
  /// Starts a task of `total` units (0 = unknown), labelled `label`.
  void begin(const std::string& label, double total);
  /// Reports `done` units so far (cheap to call every step; it rate-limits itself).
  void update(double done);
  void end();
  /// Also reports to `listener(label, done, total, final)` (the Python bindings' callback): at begin(), from
  /// update() at most once per `interval_s` of wall time (0: every update), and at end() with final = true;
  /// called also when quiet.
  using Listener = std::function<void(const std::string& label, double done, double total, bool final)>;
  void set_listener(Listener listener, double interval_s = 0.1) {
    listener_ = std::move(listener);
    listener_interval_ = interval_s;
  }

 private:
  void print(double now, bool final);
  bool quiet_, terminal_;
  std::string label_;
  double total_ = 0, last_print_ = -1e30, start_ = 0;
  double done_ = 0;      ///< units done so far
  bool active_ = false;  ///< between begin() and end()
  Listener listener_;
  double last_listened_ = -1e30;    ///< wall time of the last listener call [s]
  double listener_interval_ = 0.1;  ///< least wall time between listener calls from update() [s]
};

struct RunContext {
  const io::Case& kase;
  std::filesystem::path out_dir;  ///< results folder (exists)
  nlohmann::json& summary;        ///< summary.json being built; a stage adds its own top-level key
  StageTimes& times;              ///< wall seconds per stage (summary `timing`)
  Progress& progress;
  int threads = 1;                     ///< OpenMP threads to use
  std::optional<blocks::Model> model;  ///< set by "cut" (or by whatever builds blocks), read by later stages
  /// results.h5 / results.xdmf of the model, opened by the stage that sets `model`; later stages add
  /// time series to it with results->add_snapshot(...).
  std::optional<io::ResultsWriter> results;
  // ---- checkpoint / restart (docs/reliability.md), set by the CLI ----
  std::int64_t checkpoint_every = 0;        ///< mechanics steps between checkpoints; 0 = none
  std::filesystem::path checkpoint_path{};  ///< where checkpoints are written (also on a stop request)
  std::filesystem::path restart_from{};     ///< checkpoint to continue from; empty = start afresh
  const std::atomic<bool>* stop = nullptr;  ///< raised by SIGINT / SIGTERM: checkpoint and stop
  bool interrupted = false;                 ///< set by a stage that stopped on `stop`
  /// Set by the "keyblock" stage when it screened a cut model: the blocks it flags for a dynamic check
  /// (keyblock::Screen::dynamic_check), read by "mechanics" to warn when one of them is fixed.
  std::optional<std::vector<int>> keyblock_flagged{};
  /// Warnings of summary["warnings"] already printed on stderr (warn_now); the CLI prints the rest at the end.
  std::size_t* warnings_printed = nullptr;
  // ---- what the mechanics stage leaves for callers that read it after the stage (Python bindings) ----
  std::optional<engine::World> world{};                 ///< the world at the end of the run, contacts installed
  std::optional<engine::RunReport> mechanics_report{};  ///< its run report (history records)
  /// What the flow stage leaves (not with [flow.study]): network, discretisation and solution on the
  /// case's apertures.
  std::shared_ptr<const flow::FlowRun> flow{};
  // ---- ranks (docs/performance/distributed.md) ----
  /// The ranks of the run (serial_comm() unless started by mpirun in a TALUS_MPI build). The "cut" stage
  /// runs on every rank (blocks::cut_on_ranks); the other stages run on rank 0, and only rank 0 writes
  /// results and summary.json.
  const Comm* comm = &serial_comm();
};

/// Stages that run on every rank of a distributed run; the others run on rank 0 while the rest wait.
bool runs_on_every_rank(const std::string& stage);
/// Adds `message` to the summary's warnings and prints every warning not yet printed on stderr at once
/// ("talus: warning: ..."), for what the user should know before a long run goes on.
void warn_now(RunContext& ctx, const std::string& message);

using StageFunction = std::function<void(RunContext&)>;

/// Stage registry: name -> function. Unknown names are an InputError naming the `stages` key.
/// Every name of io::kStageNames is registered.
StageFunction find_stage(const std::string& name);

void run_cut(RunContext& ctx);
void run_keyblock(RunContext& ctx);
void run_mechanics(RunContext& ctx);
void run_flow(RunContext& ctx);
/// The `flow` summary keys (docs/summary/flow.md) of run `r` under settings `s`, timings included.
nlohmann::json flow_summary(const flow::FlowRun& r, const flow::FlowSettings& s);
/// The contact settings of the mechanics stage for case `c`: [contact], [joint] and the contact keys of
/// [mechanics]; for a cut `model` (else nullptr) one joint law per fracture, the joint set's strength
/// overrides over [joint] (docs/engine.md, "Laws per joint set and rock bridges").
engine::ContactModelSettings contact_settings(const io::Case& c, const blocks::Model* model);

}  // namespace talus::app
