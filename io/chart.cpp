#include "io/chart.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

extern char** environ;

namespace talus::io {

namespace {

// gnuplot single-quoted string: only the quote itself needs escaping (doubled).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'') out += '\'';
    out += ch;
  }
  return out + "'";
}

void append_number(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "NaN";
    return;
  }  // gnuplot: a missing point
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

const char* style_name(ChartSeries::Style s) {
  switch (s) {
    case ChartSeries::Style::Lines: return "lines";
    case ChartSeries::Style::Points: return "points";
    case ChartSeries::Style::LinesPoints: return "linespoints";
  }
  return "lines";
}

std::string first_line(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line, text;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t^") != std::string::npos) {  // skip gnuplot's caret-only pointer lines
      text = line;
      if (line.find("rror") != std::string::npos || line.find("warning") != std::string::npos) break;
    }
  return text;
}

}  // namespace

std::optional<std::string> write_chart_png(const Chart& chart, const std::filesystem::path& png) {
  const std::string what = "chart '" + png.filename().string() + "' not drawn: ";
  std::size_t points = 0;
  for (const auto& s : chart.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("chart '" + png.string() + "': series '" + s.label + "' has " +
                                  std::to_string(s.x.size()) + " x values and " + std::to_string(s.y.size()) +
                                  " y values");
    points += s.x.size();
  }
  if (points == 0) return what + "no data" + (chart.empty_reason.empty() ? "" : " (" + chart.empty_reason + ")");
  // Points gnuplot can draw: finite, and above 0 on a log axis. Without one it would fail with "all
  // points y value undefined": say why instead.
  std::size_t drawable = 0;
  for (const auto& s : chart.series)
    for (std::size_t i = 0; i < s.x.size(); ++i)
      drawable +=
          std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!chart.log_x || s.x[i] > 0) && (!chart.log_y || s.y[i] > 0)
          ? 1
          : 0;
  if (drawable == 0)
    return what + "none of its " + std::to_string(points) + " values can be drawn (" +
        (chart.log_y || chart.log_x ? "none is finite and above 0 on the log axis" : "none is finite") + ")" +
        (chart.empty_reason.empty() ? "" : ": " + chart.empty_reason);

  const std::filesystem::path target = std::filesystem::absolute(png);
  std::filesystem::path dat = target, script = target;
  dat.replace_extension(".dat");
  script.replace_extension(".gp");
  const std::filesystem::path tmp = temporary_path(target);

  std::string data;
  for (const auto& s : chart.series) {
    data += "# " + s.label + "\n";
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      append_number(data, s.x[i]);
      data += ' ';
      append_number(data, s.y[i]);
      data += '\n';
    }
    data += s.x.empty() ? "NaN NaN\n\n\n" : "\n\n";  // two blank lines end a gnuplot index block
  }
  write_file_atomic(dat, data);

  std::ostringstream gp;
  gp << "# Drawn by Talus; redraw with: gnuplot " << script.filename().string() << "\n"
     << "set terminal pngcairo size " << chart.width << "," << chart.height << " noenhanced\n"
     << "set output " << quoted(tmp.string()) << "\n"
     << "set title " << quoted(chart.title) << "\n"
     << "set xlabel " << quoted(chart.x_label) << "\n"
     << "set ylabel " << quoted(chart.y_label) << "\n"
     << "set grid\nset key outside right top\nset datafile missing 'NaN'\n";
  if (chart.log_x) gp << "set logscale x\n";
  if (chart.log_y) gp << "set logscale y\n";
  gp << "plot ";
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    const auto& s = chart.series[k];
    gp << (k ? ", \\\n     " : "") << quoted(dat.string()) << " index " << k << " using 1:2 with "
       << style_name(s.style) << " title " << quoted(s.label);
  }
  gp << "\nset output\n";
  write_file_atomic(script, gp.str());

  return run_gnuplot(script, tmp, target, what);
}

std::optional<std::string> run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& tmp,
                                       const std::filesystem::path& target, const std::string& what) {
  std::filesystem::path log = script;
  log.replace_extension(".gp.log");
  const char* env = std::getenv("TALUS_GNUPLOT");
  const std::string program = env && *env ? env : "gnuplot";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string script_arg = script.string();
  char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(script_arg.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    std::filesystem::remove(log);
    if (rc == ENOENT) return what + "'" + program + "' is not installed (Debian package gnuplot-nox)";
    return what + "cannot start '" + program + "': " + std::strerror(rc);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return what + "cannot wait for '" + program + "': " + std::strerror(errno);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::error_code ec;
  if (!ok || !std::filesystem::exists(tmp, ec) || std::filesystem::file_size(tmp, ec) == 0) {
    const std::string reason = first_line(log);
    std::filesystem::remove(log, ec);
    std::filesystem::remove(tmp, ec);
    return what + program + " failed" + (reason.empty() ? std::string() : ": " + reason);
  }
  std::filesystem::remove(log, ec);
  commit_atomic(tmp, target);
  return std::nullopt;
}

}  // namespace talus::io
