// Atomic writes, CSV, charts, summary JSON conversion.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/chart.hpp"
#include "io/csv.hpp"
#include "io/summary.hpp"

namespace fs = std::filesystem;
using namespace talus::io;

#include "support/run_talus.hpp"

namespace {
fs::path fresh_dir(const std::string& name) { return talus::testing::fresh_dir("test_out_" + name); }
using talus::testing::slurp;

}  // namespace

TEST(AtomicFile, ReplacesWholeFileAndOpenReadersKeepTheOldOne) {
  const fs::path dir = fresh_dir("atomic");
  const fs::path p = dir / "a.txt";
  write_file_atomic(p, "old content\n");
  std::ifstream reader(p);  // opened before the replacement
  write_file_atomic(p, "new\n");
  // rename() swaps the directory entry: the open reader still sees the complete old file, not a
  // truncated or mixed one (which is what an in-place rewrite would give it).
  std::stringstream s;
  s << reader.rdbuf();
  EXPECT_EQ(s.str(), "old content\n");
  EXPECT_EQ(slurp(p), "new\n");
  EXPECT_FALSE(fs::exists(temporary_path(p)));
  EXPECT_THROW(write_file_atomic(dir / "no" / "such" / "dir.txt", "x"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Csv, TextRoundTripsNumbersExactly) {
  CsvTable t({"time_s", "energy, J", "say \"hi\""});
  t.add_row({0.1, 1.0 / 3.0, -2.5e-300});
  t.add_row({NAN, INFINITY, -INFINITY});
  EXPECT_THROW(t.add_row({1.0}), std::invalid_argument);
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_THROW(CsvTable({}), std::invalid_argument);
  const std::string text = t.text();
  std::istringstream in(text);
  std::string header, row1, row2;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_EQ(header, "time_s,\"energy, J\",\"say \"\"hi\"\"\"");
  EXPECT_EQ(row2, "nan,inf,-inf");
  // Parse row 1 back: shortest round-trip form reproduces the doubles bit for bit.
  std::vector<double> back;
  std::size_t start = 0;
  while (start <= row1.size()) {
    const std::size_t comma = std::min(row1.find(',', start), row1.size());
    double x = 0;
    std::from_chars(row1.data() + start, row1.data() + comma, x);
    back.push_back(x);
    start = comma + 1;
  }
  EXPECT_EQ(back, (std::vector<double>{0.1, 1.0 / 3.0, -2.5e-300}));
  EXPECT_EQ(t.column("time_s")[0], 0.1);
  EXPECT_THROW(t.column("nope"), std::out_of_range);
  const fs::path dir = fresh_dir("csv");
  t.write(dir / "t.csv");
  EXPECT_EQ(slurp(dir / "t.csv"), text);
  fs::remove_all(dir);
}

TEST(Chart, DrawsPngWithGnuplotAndKeepsScript) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  const fs::path dir = fresh_dir("chart");
  Chart c;
  c.title = "decay_test";
  c.x_label = "time [s]";
  c.y_label = "energy [J]";
  c.log_y = true;
  ChartSeries s{"e(t)", {}, {}};
  for (int i = 0; i < 50; ++i) {
    s.x.push_back(0.1 * i);
    s.y.push_back(std::exp(-0.1 * i));
  }
  c.series.push_back(s);
  c.series.push_back({"it's points", {0, 1}, {1, 0.5}, ChartSeries::Style::Points});
  const auto warning = write_chart_png(c, dir / "energy.png");
  EXPECT_FALSE(warning) << *warning;
  const std::string png = slurp(dir / "energy.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));  // PNG signature
  EXPECT_TRUE(fs::exists(dir / "energy.gp"));
  EXPECT_TRUE(fs::exists(dir / "energy.dat"));
  EXPECT_FALSE(fs::exists(dir / "energy.png.tmp"));
  EXPECT_FALSE(fs::exists(dir / "energy.gp.log"));
  fs::remove_all(dir);
}

TEST(Chart, MissingGnuplotIsAWarningNotAnError) {
  const fs::path dir = fresh_dir("nognuplot");
  ::setenv("TALUS_GNUPLOT", "talus-no-such-gnuplot", 1);
  Chart c;
  c.series.push_back({"a", {0, 1}, {0, 1}});
  const auto warning = write_chart_png(c, dir / "a.png");
  ::unsetenv("TALUS_GNUPLOT");
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("a.png"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("not installed"), std::string::npos) << *warning;
  EXPECT_FALSE(fs::exists(dir / "a.png"));
  // No data and mismatched series.
  EXPECT_TRUE(write_chart_png(Chart{}, dir / "b.png"));
  Chart bad;
  bad.series.push_back({"a", {0, 1}, {0}});
  EXPECT_THROW(write_chart_png(bad, dir / "c.png"), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Chart, FailingGnuplotIsAWarningNamingTheCause) {
  const fs::path dir = fresh_dir("badgnuplot");
  ::setenv("TALUS_GNUPLOT", "false", 1);  // exits 1 without writing anything
  Chart c;
  c.series.push_back({"a", {0, 1}, {0, 1}});
  const auto warning = write_chart_png(c, dir / "a.png");
  ::unsetenv("TALUS_GNUPLOT");
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("failed"), std::string::npos) << *warning;
  EXPECT_FALSE(fs::exists(dir / "a.png"));
  EXPECT_FALSE(fs::exists(dir / "a.png.tmp"));
  fs::remove_all(dir);
}

TEST(Summary, TomlToJsonKeepsTypesAndStructure) {
  std::istringstream s(
      "a = 1\nb = 2.5\nc = \"x\"\nd = [1, 2]\ne = inf\nf = true\n[t]\ng = [[1.0, 2.0]]\n[[arr]]\nh = 3\n");
  const TomlValue v = toml::parse<toml::discard_comments, std::map, std::vector>(s, "x.toml");
  const nlohmann::json j = toml_to_json(v);
  EXPECT_EQ(j["a"], 1);
  EXPECT_TRUE(j["a"].is_number_integer());
  EXPECT_EQ(j["b"], 2.5);
  EXPECT_EQ(j["c"], "x");
  EXPECT_EQ(j["d"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["e"], "inf");
  EXPECT_EQ(j["f"], true);
  EXPECT_EQ(j["t"]["g"][0][1], 2.0);
  EXPECT_EQ(j["arr"][0]["h"], 3);
  nlohmann::json sum;
  add_warning(sum, "w1");
  add_warning(sum, "w2");
  EXPECT_EQ(sum["warnings"], nlohmann::json::array({"w1", "w2"}));
  EXPECT_STREQ(status_name(RunStatus::NumericalFailure), "numerical_failure");
}
