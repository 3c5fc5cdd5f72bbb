#include "interrupt.hpp"

#include <signal.h>

#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace talus::python {

namespace {
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_sigint = 0;
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_sigint(int) {
  g_sigint = 1;
  g_stop.store(true);
}
}  // namespace

std::atomic<bool>& stop_flag() { return g_stop; }

StopSignals::StopSignals() {
  g_sigint = 0;
  g_stop.store(false);
  py::module_ threading = py::module_::import("threading");
  py::module_ signal = py::module_::import("signal");
  const bool main_thread = threading.attr("current_thread")().is(threading.attr("main_thread")());
  if (!main_thread || !signal.attr("getsignal")(SIGINT).is(signal.attr("default_int_handler"))) return;
  struct sigaction sa = {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;  // SA_RESTART: interrupted file writes resume
  installed_ = sigaction(SIGINT, &sa, &previous_) == 0;
}

StopSignals::~StopSignals() {
  if (installed_) sigaction(SIGINT, &previous_, nullptr);
}

bool StopSignals::interrupted() const { return g_sigint != 0; }

ThreadCount::ThreadCount(int threads) {
#ifdef _OPENMP
  previous_ = omp_get_max_threads();
  if (threads > 0) omp_set_num_threads(threads);
  threads_ = omp_get_max_threads();
#else
  (void)threads;
#endif
}

ThreadCount::~ThreadCount() {
#ifdef _OPENMP
  omp_set_num_threads(previous_);
#endif
}

ProgressBridge::ProgressBridge(app::Progress& progress, py::object callback, double interval_s)
    : progress_(progress), callback_(std::move(callback)) {
  if (callback_.is_none()) return;
  if (!(interval_s >= 0)) throw std::invalid_argument("progress_interval must be >= 0 seconds");
  progress_.set_listener(
      [this](const std::string& label, double done, double total, bool final) {
        if (error_) return;
        py::gil_scoped_acquire gil;
        try {
          callback_(label, done, total, final);
        } catch (py::error_already_set& e) {
          error_.emplace(std::move(e));
          g_stop.store(true);
        }
      },
      interval_s);
}

ProgressBridge::~ProgressBridge() { progress_.set_listener({}); }

void ProgressBridge::rethrow() {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

std::string ProgressBridge::error() const { return error_ ? std::string(error_->what()) : std::string(); }

void raise_keyboard_interrupt(const std::string& message) {
  PyErr_SetString(PyExc_KeyboardInterrupt, message.c_str());
  throw py::error_already_set();
}

}  // namespace talus::python
