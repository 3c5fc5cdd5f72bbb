#pragma once
/// PNG line charts drawn by gnuplot (Debian package gnuplot-nox), for results a person would rather look
/// at than read. A missing or failing gnuplot never fails a run: write_chart_png() returns a warning
/// for summary.json `warnings` instead (see io::add_warning).
///
///   io::Chart c;
///   c.title = "Kinetic energy"; c.x_label = "time [s]"; c.y_label = "energy [J]"; c.log_y = true;
///   c.series.push_back({"kinetic", t, ek});
///   if (auto w = io::write_chart_png(c, out_dir / "energy.png")) io::add_warning(ctx.summary, *w);
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace talus::io {

struct ChartSeries {
  enum class Style { Lines, Points, LinesPoints };
  std::string label;      ///< legend entry
  std::vector<double> x;  ///< abscissae (same length as y)
  std::vector<double> y;  ///< ordinates; NaN = gap in the line
  Style style = Style::Lines;
};

struct Chart {
  std::string title;
  std::string x_label;  ///< axis label with unit, e.g. "time [s]"
  std::string y_label;
  std::vector<ChartSeries> series;
  bool log_x = false, log_y = false;
  int width = 900, height = 600;  ///< [pixels]
  /// Why the chart may have nothing to plot, for the warning when it has not (e.g. "no block is free").
  std::string empty_reason;
};

/// Draws `chart` into `png`. Writes `<stem>.dat` (the data, one gnuplot index block per series) and
/// `<stem>.gp` (the script) beside it and keeps them, so the chart can be redrawn or restyled with
/// `gnuplot <stem>.gp`; gnuplot writes `<png>.tmp`, which is renamed over `png` (atomic).
/// Returns std::nullopt when the PNG was written, otherwise a warning naming the chart and the cause
/// (gnuplot not installed, gnuplot failed, no data, no point that can be drawn: none finite, or none above
/// 0 on a log axis, followed by `empty_reason`). Throws std::invalid_argument if a series has x and
/// y of different lengths, std::runtime_error if the data or script cannot be written.
/// The gnuplot program is `gnuplot` from PATH, or the value of the environment variable TALUS_GNUPLOT.
std::optional<std::string> write_chart_png(const Chart& chart, const std::filesystem::path& png);

/// Runs gnuplot on `script`, which writes `tmp`; renames `tmp` over `target` when gnuplot succeeded.
/// Returns std::nullopt on success, else `what` followed by the cause (for a summary warning).
std::optional<std::string> run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& tmp,
                                       const std::filesystem::path& target, const std::string& what);

}  // namespace talus::io
