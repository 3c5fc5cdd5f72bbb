#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "app/stage.hpp"

namespace talus::app {

namespace {
double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  return buf;
}

constexpr double kTerminalInterval = 0.1;  // [s] between redraws of the bar
constexpr double kLineInterval = 10.0;     // [s] between plain lines (logs, CI)
constexpr int kBarWidth = 30;              // characters
}  // namespace

void Progress::begin(const std::string& label, double total) {
  label_ = label;
  total_ = total > 0 ? total : 0;
  start_ = now_s();
  done_ = 0;
  active_ = true;
  // First plain line only after one interval: short tasks print nothing.
  last_print_ = terminal_ ? -1e30 : start_;
  last_listened_ = start_;
  if (listener_) listener_(label_, 0.0, total_, false);
}

void Progress::update(double done) {
  done_ = done;
  if (!active_) return;
  if (listener_) {
    const double t = now_s();
    if (t - last_listened_ >= listener_interval_) {
      last_listened_ = t;
      listener_(label_, done_, total_, false);
    }
  }
  if (quiet_) return;
  const double t = now_s();
  if (t - last_print_ < (terminal_ ? kTerminalInterval : kLineInterval)) return;
  print(t, false);
}

void Progress::end() {
  if (!active_) return;
  if (!quiet_ && (terminal_ || last_print_ > start_)) print(now_s(), true);
  active_ = false;
  if (listener_) listener_(label_, done_, total_, true);
}

void Progress::print(double now, bool final) {
  last_print_ = now;
  const double elapsed = now - start_;
  const double rate = elapsed > 0 ? done_ / elapsed : 0.0;
  const double fraction = total_ > 0 ? std::min(1.0, done_ / total_) : 0.0;
  const double eta = (total_ > 0 && rate > 0) ? (total_ - done_) / rate : NAN;
  char counts[96];
  if (total_ > 0) std::snprintf(counts, sizeof counts, "%.0f/%.0f (%3.0f%%)", done_, total_, 100 * fraction);
  else std::snprintf(counts, sizeof counts, "%.0f", done_);
  char tail[96];
  if (final) std::snprintf(tail, sizeof tail, "%.3g/s, done in %s", rate, duration(elapsed).c_str());
  else std::snprintf(tail, sizeof tail, "%.3g/s, ETA %s", rate, total_ > 0 ? duration(eta).c_str() : "?");
  if (terminal_) {
    std::string bar;
    if (total_ > 0) {
      const int filled = static_cast<int>(std::lround(fraction * kBarWidth));
      bar = "[" + std::string(filled, '#') + std::string(kBarWidth - filled, ' ') + "] ";
    }
    std::fprintf(stderr, "\r\033[K%s %s%s %s%s", label_.c_str(), bar.c_str(), counts, tail, final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %s, %s\n", label_.c_str(), counts, tail);
  }
  std::fflush(stderr);
}

}  // namespace talus::app
