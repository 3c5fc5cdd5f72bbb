// The flow cases in cases/flow/ run end to end through the `talus` executable: summary keys hold the
// closed-form answers, results.xdmf references datasets that exist in results.h5 with the stated shapes,
// and the DFN study writes its table.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "io/csv.hpp"
#include "io/hdf5.hpp"

namespace fs = std::filesystem;

namespace {

nlohmann::json run(const std::string& command, const std::string& file, const fs::path& out,
                   const std::string& extra = "") {
  fs::remove_all(out);
  const std::string cmd = std::string(TALUS_BINARY_DIR) + "/bin/talus " + command + " " + TALUS_SOURCE_DIR +
      "/cases/flow/" + file + " --quiet --out " + out.string() + " " + extra + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  nlohmann::json j;
  if (in) in >> j;
  return j;
}

}  // namespace

// Q = rho g b^3 W dh / (12 mu L) = 9810 * 8e-12 * 3 * 2 / (12e-3 * 10) = 3.924e-6 m^3/s, to 1e-10.
TEST(FlowCases, SingleFractureCubicLawThroughTheCli) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_single";
  for (const char* method : {"mesh", "graph"}) {
    const nlohmann::json j =
        run("flow", "single_fracture.toml", out, std::string("--set flow.discretisation=\"") + method + "\"");
    ASSERT_TRUE(j.contains("flow")) << j.dump();
    EXPECT_NEAR(j["flow"]["inflow"].get<double>() / 3.924e-6, 1.0, 1e-10) << method;
    EXPECT_NEAR(j["flow"]["outflow"].get<double>() / 3.924e-6, 1.0, 1e-10) << method;
    EXPECT_TRUE(j["flow"]["percolates"].get<bool>());
    EXPECT_EQ(j["stages"], nlohmann::json::array({"flow"}));
    EXPECT_TRUE(j["timing"].contains("flow_s"));
    EXPECT_TRUE(fs::exists(out / "flow_network.png"));
  }
}

// Every DataItem of results.xdmf names a dataset of results.h5 with the dimensions the XDMF states.
TEST(FlowCases, ResultsXdmfReferencesExistingDatasets) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_xdmf";
  run("flow", "single_fracture.toml", out, "--set flow.tensor=true");
  std::ifstream in(out / "results.xdmf");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string x = ss.str();
  const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*>results\\.h5:([^<]+)</DataItem>");
  auto f = talus::io::h5::File::open(out / "results.h5");
  int n = 0;
  for (auto it = std::sregex_iterator(x.begin(), x.end(), item); it != std::sregex_iterator(); ++it, ++n) {
    const std::string path = (*it)[2].str().substr(1);
    ASSERT_TRUE(f.exists(path)) << path;
    std::string dims;
    for (std::size_t d : f.dims(path)) dims += (dims.empty() ? "" : " ") + std::to_string(d);
    EXPECT_EQ(dims, (*it)[1].str()) << path;
  }
  EXPECT_GE(n, 12);  // topology, geometry, head, pressure, three tensor heads, fracture, flux, velocity, ...
  EXPECT_NE(x.find("TopologyType=\"Triangle\""), std::string::npos);
  const std::vector<double> head = f.read_doubles("flow/node/head");
  for (double h : head) {
    EXPECT_GE(h, 1.0 - 1e-12);
    EXPECT_LE(h, 3.0 + 1e-12);
  }
}

// The DFN study: 10 intensities x 10 seeds in the CSV; the share of percolating seeds grows from 0 to 1
// with P32 and the mean permeability grows with it; the percolation threshold is reported.
TEST(FlowCases, DfnStudyShowsThePercolationThreshold) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_study";
  const nlohmann::json j = run("run", "dfn_p32_study.toml", out);
  ASSERT_TRUE(j.contains("flow")) << j.dump();
  const auto& st = j["flow"]["study"];
  const auto perc = st["percolating_fraction"].get<std::vector<double>>();
  const auto k = st["k_mean"].get<std::vector<double>>();
  ASSERT_EQ(perc.size(), 10u);
  EXPECT_EQ(perc.front(), 0.0);
  EXPECT_EQ(perc.back(), 1.0);
  EXPECT_EQ(k.front(), 0.0);
  for (std::size_t i = 1; i < k.size(); ++i) EXPECT_GE(k[i], k[i - 1]) << i;
  EXPECT_TRUE(st["percolation_p32"].is_number());
  std::ifstream csv(out / "flow_study.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 1 + 100);
  EXPECT_TRUE(fs::exists(out / "flow_study_k.png"));
  EXPECT_TRUE(fs::exists(out / "flow_study_percolation.png"));
  EXPECT_LT(j["timing"]["total_s"].get<double>(), 120.0);
}

// Snow's tensor through the CLI: the diagonal of the case's comment, off-diagonals zero, to 1e-9.
TEST(FlowCases, SnowThreeOrthogonalSets) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_snow";
  const nlohmann::json j = run("run", "snow_three_sets.toml", out);
  ASSERT_TRUE(j.contains("flow")) << j.dump();
  const auto k = j["flow"]["tensor"]["permeability"];
  const double exact[3] = {8e-12 / 24 + 3.375e-12 / 18, 1e-12 / 12 + 3.375e-12 / 18, 1e-12 / 12 + 8e-12 / 24};
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(k[i][c].get<double>() / exact[i], i == c ? 1.0 : 0.0, 1e-9) << i << " " << c;
  EXPECT_LT(j["flow"]["tensor"]["asymmetry"].get<double>(), 1e-10);
  EXPECT_EQ(j["flow"]["network"]["fractures"].get<int>(), 6 + 3 + 4);
}
