#pragma once
/// Ctrl-C, threads and progress around a long C++ call made with the GIL released, as the CLI does it:
/// SIGINT raises a stop flag that the mechanics run polls (it checkpoints and stops), and the binding
/// then raises KeyboardInterrupt.
#include <atomic>
#include <csignal>
#include <optional>
#include <string>

#include "app/stage.hpp"
#include "convert.hpp"

namespace talus::python {

/// Raised by SIGINT while a StopSignals is alive; polled by engine::run (RunControl::stop).
std::atomic<bool>& stop_flag();

/// While alive, SIGINT raises stop_flag() instead of Python's KeyboardInterrupt (which cannot interrupt
/// C++ code): installed only on the main thread and only while Python's own handler is in place (not
/// when the user set one, or SIG_IGN). A second SIGINT acts as SIG_DFL, ending the process at once, as in
/// the CLI (files are written atomically, so none is left half written). Restores the handler on exit.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// True if a SIGINT arrived while this guard was installed.
  bool interrupted() const;

 private:
  bool installed_ = false;
  struct sigaction previous_ {};
};

/// OpenMP threads for the duration of a call (0 = leave as is); restores the previous count.
class ThreadCount {
 public:
  explicit ThreadCount(int threads);
  ~ThreadCount();
  ThreadCount(const ThreadCount&) = delete;
  ThreadCount& operator=(const ThreadCount&) = delete;
  int threads() const { return threads_; }

 private:
  int previous_ = 0, threads_ = 1;
};

/// Progress of a call: calls the Python `callback(stage, done, total, final)` (with the GIL) through
/// app::Progress's listener. An exception raised by the callback is kept, raises the stop flag (the
/// mechanics run checkpoints and stops) and is re-raised by rethrow() after the call.
class ProgressBridge {
 public:
  /// `interval_s`: least wall time between the callback's calls during the call (0: every update).
  ProgressBridge(app::Progress& progress, py::object callback, double interval_s);
  ~ProgressBridge();
  ProgressBridge(const ProgressBridge&) = delete;
  ProgressBridge& operator=(const ProgressBridge&) = delete;
  void rethrow();
  /// The error the callback raised, as text ("" if none).
  std::string error() const;

 private:
  app::Progress& progress_;
  py::object callback_;
  std::optional<py::error_already_set> error_;
};

/// Raises KeyboardInterrupt with `message`.
[[noreturn]] void raise_keyboard_interrupt(const std::string& message);

}  // namespace talus::python
