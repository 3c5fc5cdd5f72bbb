// talus.Run: the stages of `talus run` (app/) on one case, one by one or all, with the summary the CLI
// writes, progress, Ctrl-C after a checkpoint, and the GIL released while a stage runs.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include <unistd.h>

#include "app/stage.hpp"
#include "bindings.hpp"
#include "core/version.hpp"
#include "interrupt.hpp"
#include "io/summary.hpp"

namespace talus::python {

namespace {

namespace fs = std::filesystem;

class Run {
 public:
  Run(std::shared_ptr<const io::Case> kase, std::optional<fs::path> out, int threads, py::object progress,
      double progress_interval, std::int64_t checkpoint_every, std::optional<fs::path> checkpoint,
      std::optional<fs::path> restart, bool write_summary)
      : kase_(std::move(kase)),
        progress_(!progress.is_none() && !progress.is(py::bool_(true)), ::isatty(2) == 1),
        progress_interval_(progress_interval),
        threads_(threads),
        write_summary_(write_summary) {
    if (progress.is(py::bool_(false)) || progress.is(py::bool_(true))) progress = py::none();
    callback_ = std::move(progress);
    const io::Case& c = *kase_;
    const fs::path dir = out ? *out : fs::path("out") / c.name;
    const bool mechanics = std::find(c.stages.begin(), c.stages.end(), "mechanics") != c.stages.end();
    if ((restart || checkpoint_every > 0) && !mechanics)
      throw InputError(c.file, 0, "stages",
                       std::string(restart ? "restart" : "checkpoint_every") +
                           " needs a 'mechanics' stage, and the case runs: " + join(c.stages));
    fs::create_directories(dir);
    summary_path_ = dir / "summary.json";
    summary_["talus_version"] = kVersion;
    summary_["command"] = "python";
    summary_["case"] = io::toml_to_json(c.resolved);
    summary_["stages"] = c.stages;
    summary_["threads"] = ThreadCount(threads_).threads();
    ctx_ = std::make_unique<app::RunContext>(app::RunContext{
        c, dir, summary_, times_, progress_, summary_["threads"].get<int>(), std::nullopt, std::nullopt});
    ctx_->checkpoint_every = checkpoint_every;
    ctx_->checkpoint_path = checkpoint ? *checkpoint : dir / "checkpoint.h5";
    if (restart) ctx_->restart_from = *restart;
    ctx_->stop = &stop_flag();
  }

  /// Runs one stage; KeyboardInterrupt after it if Ctrl-C arrived.
  void run_stage(const std::string& name) {
    StopSignals signals;
    execute(name);
    if (stop_flag().load()) interrupted(signals);
  }

  /// Runs the case's stages that have not run yet, in order. After Ctrl-C, as the CLI: the remaining
  /// stages are skipped except 'cut' and 'mechanics' (which checkpoints at once and stops), so that the
  /// run can be continued with restart=; then KeyboardInterrupt.
  void run_all() {
    StopSignals signals;
    std::vector<std::string> plan;
    for (const auto& s : kase_->stages)
      if (!ran(s)) plan.push_back(s);
    const bool mechanics = std::find(plan.begin(), plan.end(), "mechanics") != plan.end();
    for (const auto& name : plan) {
      if (stop_flag().load() && !(name == "mechanics" || (name == "cut" && mechanics))) break;
      execute(name);
    }
    if (stop_flag().load()) interrupted(signals);
  }

  py::object summary() const { return to_python(summary_); }
  const std::vector<std::string>& stages_done() const { return done_; }
  const io::Case& kase() const { return *kase_; }
  std::shared_ptr<const io::Case> case_ptr() const { return kase_; }
  const app::RunContext& context() const { return *ctx_; }
  const fs::path& summary_path() const { return summary_path_; }
  bool was_interrupted() const { return ctx_->interrupted || status_ == "interrupted"; }
  /// FlowResults of the flow stage, made once (its re-solves share one set of systems), else None.
  py::object flow() {
    if (!ctx_->flow) return py::none();
    if (flow_.is_none()) flow_ = flow_results(ctx_->flow, kase_->flow);
    return flow_;
  }

 private:
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }
  bool ran(const std::string& name) const { return std::find(done_.begin(), done_.end(), name) != done_.end(); }

  void execute(const std::string& name) {
    app::StageFunction f;
    try {
      f = app::find_stage(name);
      if (ran(name))
        throw InputError("", 0, "case.stages",
                         "stage \"" + name + "\" already ran in this Run; make a new talus.Run to run it again");
    } catch (const InputError& e) {
      raise_input_error(e, kase_->file);
    }
    ThreadCount threads(threads_);
    ProgressBridge bridge(progress_, callback_, progress_interval_);
    try {
      py::gil_scoped_release release;
      ScopedStage t(times_, name);
      f(*ctx_);
    } catch (const InputError& e) {
      fail_input(e);
    } catch (const NumericalError& e) {
      finish("numerical_failure", kase_->file + ": " + e.what());
      throw;
    } catch (const std::exception& e) {
      finish("error", e.what());
      throw;
    }
    done_.push_back(name);
    const std::string callback_error = bridge.error();
    finish(callback_error.empty() ? "ok" : "error",
           callback_error.empty() ? "" : "the progress callback raised " + callback_error);
    warn_new();
    bridge.rethrow();
  }

  /// summary.json as the CLI ends it: status, error, timing; written atomically.
  void finish(const std::string& status, const std::string& message) {
    status_ = status;
    summary_["status"] = status;
    if (message.empty()) summary_.erase("error");
    else summary_["error"] = message;
    nlohmann::json timing = nlohmann::json::object();
    for (const auto& [n, s] : times_.seconds()) timing[n + "_s"] = s;
    timing["total_s"] = total_.seconds();
    summary_["timing"] = timing;
    if (write_summary_) io::write_json_atomic(summary_path_, summary_);
  }
  /// finish() for an InputError, then raises it located at the case file.
  [[noreturn]] void fail_input(const InputError& e) {
    // The message the CLI prints: an error without a file gets the case file in front.
    finish("bad_input", e.file().empty() ? kase_->file + ": " + e.what() : std::string(e.what()));
    raise_input_error(e, kase_->file);
  }

  void warn_new() {
    if (!summary_.contains("warnings")) return;
    const nlohmann::json& w = summary_["warnings"];
    for (; warnings_seen_ < w.size(); ++warnings_seen_)
      if (PyErr_WarnEx(warning_type().ptr(), w[warnings_seen_].get<std::string>().c_str(), 1) != 0)
        throw py::error_already_set();
  }

  [[noreturn]] void interrupted(const StopSignals& signals) {
    ctx_->interrupted = true;
    if (signals.interrupted()) summary_["signal"] = "SIGINT";
    finish("interrupted", "");
    std::string msg = "talus: interrupted";
    if (summary_.contains("checkpoint"))
      msg += "; continue with talus.Run(case, restart=\"" + summary_["checkpoint"]["file"].get<std::string>() + "\")";
    raise_keyboard_interrupt(msg);
  }

  std::shared_ptr<const io::Case> kase_;
  nlohmann::json summary_ = nlohmann::json::object();
  StageTimes times_;
  app::Progress progress_;
  py::object callback_;
  double progress_interval_ = 0.1;  ///< least wall time between callback calls [s]
  int threads_ = 0;
  bool write_summary_ = true;
  std::unique_ptr<app::RunContext> ctx_;
  std::vector<std::string> done_;
  fs::path summary_path_;
  std::string status_ = "ok";
  Stopwatch total_;
  std::size_t warnings_seen_ = 0;
  py::object flow_ = py::none();
};

}  // namespace

void bind_app(py::module_& m) {
  py::class_<Run>(m, "Run", R"doc(
The stages of `talus run` on one case, in this process: each stage adds its keys to the summary, writes
its results into `out` (results.h5/.xdmf, CSV, charts, summary.json after every stage, as the CLI
writes them) and leaves its data for Python: Run.model after 'cut', Run.world and Run.report after
'mechanics', Run.keyblock after 'keyblock', Run.flow after 'flow'. The GIL is released while a stage
runs.

Ctrl-C during 'mechanics' stops the run after a checkpoint (`checkpoint`, default out/checkpoint.h5)
and raises KeyboardInterrupt naming it; Run(case, restart=that file) continues it. A second Ctrl-C ends
the process at once, as in the CLI.)doc")
      .def(py::init<std::shared_ptr<const io::Case>, std::optional<fs::path>, int, py::object, double, std::int64_t,
                    std::optional<fs::path>, std::optional<fs::path>, bool>(),
           py::arg("case"), py::arg("out") = py::none(), py::arg("threads") = 0, py::arg("progress") = py::none(),
           py::arg("progress_interval") = 0.1, py::arg("checkpoint_every") = 0, py::arg("checkpoint") = py::none(),
           py::arg("restart") = py::none(), py::arg("write_summary") = true, R"doc(
A run of `case` writing into `out` (default out/<case name>, created). threads: OpenMP threads for the
stages (0: all cores or OMP_NUM_THREADS). progress: None or True = the CLI's bar on a terminal (a line
every 10 s otherwise), False = quiet, or a callable progress(stage, done, total, final) called at the
start, at most once per progress_interval seconds of wall time (default 0.1; 0 = after every step), and
once at the end with final = True (an exception it raises stops the run and is re-raised). checkpoint_every: mechanics
steps between checkpoints (0: only on Ctrl-C); checkpoint: its file; restart: a checkpoint to continue
from. write_summary: write out/summary.json after every stage. Raises InputError for restart or
checkpoint_every without a 'mechanics' stage.)doc")
      .def("run_stage", &Run::run_stage, py::arg("name"), R"doc(
Runs one stage ('cut', 'keyblock', 'mechanics' or 'flow'), whether or not the case lists it; each stage
runs at most once per Run ('flow' after 'cut' uses the cut model's fractures). Raises InputError (with file, line, key), NumericalError, or KeyboardInterrupt after
Ctrl-C.)doc")
      .def(
          "run",
          [](Run& r) {
            r.run_all();
            return r.summary();
          },
          R"doc(
Runs the case's stages that have not run yet, in order (as `talus run`); returns the summary dict.)doc")
      .def_property_readonly("summary", &Run::summary, R"doc(
The summary so far as a dict (docs/summary.md): the keys summary.json has, command 'python'.)doc")
      .def_property_readonly("stages_done", &Run::stages_done, "Stages run so far, in order.")
      .def_property_readonly("case", &Run::case_ptr, "The Case.")
      .def_property_readonly(
          "out", [](const Run& r) { return r.context().out_dir; }, "The results folder.")
      .def_property_readonly("summary_file", &Run::summary_path, "Where summary.json is written.")
      .def_property_readonly(
          "results_file",
          [](const Run& r) -> py::object {
            if (!r.context().results) return py::none();
            return py::cast(r.context().results->xdmf_path());
          },
          "results.xdmf (for ParaView) once the 'cut' stage wrote it, else None.")
      .def_property_readonly("interrupted", &Run::was_interrupted, "True if Ctrl-C stopped the run.")
      .def_property_readonly(
          "model",
          [](py::object self) -> py::object {
            const Run& r = self.cast<const Run&>();
            if (!r.context().model) return py::none();
            return py::cast(&*r.context().model, py::return_value_policy::reference_internal, self);
          },
          "The cut Model after the 'cut' stage (no copy; lives as long as the Run), else None.")
      .def_property_readonly(
          "world",
          [](py::object self) -> py::object {
            Run& r = self.cast<Run&>();
            auto& w = const_cast<app::RunContext&>(r.context()).world;
            if (!w) return py::none();
            return py::cast(&*w, py::return_value_policy::reference_internal, self);
          },
          "The World at the end of the 'mechanics' stage, contacts installed (no copy), else None.")
      .def_property_readonly(
          "report",
          [](const Run& r) -> py::object {
            if (!r.context().mechanics_report) return py::none();
            return report_dict(*r.context().mechanics_report);
          },
          "The mechanics run report (World.run's dict with the history arrays) after 'mechanics', else None.")
      .def_property_readonly("flow", &Run::flow, R"doc(
The FlowResults of the 'flow' stage (network, mesh or graph, heads, fluxes, tensor; views of the stage's
arrays, no copy), else None (also after a [flow.study], whose table is out/flow_study.csv).)doc")
      .def("__repr__", [](const Run& r) {
        std::string s;
        for (const auto& x : r.stages_done()) s += (s.empty() ? "" : ", ") + x;
        return "<talus.Run of '" + r.kase().name + "' into " + r.context().out_dir.string() + ", done: [" + s + "]>";
      });
}

}  // namespace talus::python
