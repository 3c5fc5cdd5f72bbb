// The flow cases in cases/flow/ run end to end through the `talus` executable: summary keys hold the
// closed-form answers, results.xdmf references datasets that exist in results.h5 with the stated shapes,
// and the DFN study writes its table.
#include <gtest/gtest.h>

#include <cmath>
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

// Apertures from the mechanics through the CLI (cases/flow/coupled_joints.toml): four joints normal to z closed
// by isotropic stress sigma; the linear law closes them by sigma / kn, Barton-Bandis by sigma Vm / (Kni Vm +
// sigma) (Kni = 2e10 Pa/m, Vm = 2e-4 m), both by hand, and k_xx = k_yy = b^3 / 12 (n / H = 1 per metre). The
// relaxation stops at an unbalanced-force ratio of 1e-7, which leaves the closure within about 3e-8 of its
// equilibrium (measured); the tolerance 1e-6 on closure and k is that, with room for thread and ISA order.
TEST(FlowCases, CoupledJointsCloseByTheJointLaw) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_coupled";
  for (const char* law : {"coulomb", "barton_bandis"}) {
    const nlohmann::json j = run("run", "coupled_joints.toml", out, std::string("--set 'joint.model=\"") + law + "\"'");
    ASSERT_TRUE(j.contains("flow")) << j.dump();
    const nlohmann::json& c = j["flow"]["coupling"];
    ASSERT_EQ(c["states"].size(), 3u) << law;
    EXPECT_EQ(c["face_pairs"].get<int>(), 4);
    EXPECT_EQ(c["unmatched_elements"].get<int>(), 0);
    EXPECT_EQ(c["network_builds"].get<int>(), 1);
    EXPECT_EQ(c["systems"]["tensor_factorisations"].get<int>(), 3);
    for (const nlohmann::json& s : c["states"]) {
      const double sigma = s["stress"][2].get<double>();
      const double dv = std::string(law) == "coulomb" ? sigma / 2e10 : sigma * 2e-4 / (2e10 * 2e-4 + sigma);
      const double b = 1e-4 - dv, k = b * b * b / 12.0;
      EXPECT_NEAR(s["closure"]["mean"].get<double>() / dv, 1.0, 1e-6) << law << " " << sigma;
      EXPECT_NEAR(s["closure"]["min"].get<double>() / dv, 1.0, 1e-6) << law << " " << sigma;
      EXPECT_NEAR(s["closure"]["max"].get<double>() / dv, 1.0, 1e-6) << law << " " << sigma;
      EXPECT_NEAR(s["principal"][0].get<double>() / k, 1.0, 1e-6) << law << " " << sigma;
      EXPECT_NEAR(s["principal"][1].get<double>() / k, 1.0, 1e-6) << law << " " << sigma;
      EXPECT_NEAR(s["principal"][2].get<double>() / k, 0.0, 1e-9) << law << " " << sigma;
      EXPECT_EQ(s["joints"]["in_contact"].get<int>(), 4);
      EXPECT_EQ(s["joints"]["sliding"].get<int>(), 0);
    }
    std::ifstream csv(out / "flow_coupling.csv");
    int lines = 0;
    for (std::string l; std::getline(csv, l);) ++lines;
    EXPECT_EQ(lines, 1 + 3);
    EXPECT_TRUE(fs::exists(out / "flow_coupling_k_isotropic.png"));
    EXPECT_TRUE(fs::exists(out / "flow_state_002.h5"));
  }
}

// Effective stress, one-way: a uniform joint pressure p = 0.1 MPa closes each joint by (sigma - p) / kn, as
// sigma - p would without it (same tolerance as above).
TEST(FlowCases, CoupledJointPressureLowersTheClosure) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_coupled_p";
  const nlohmann::json j = run("run", "coupled_joints.toml", out, "--set flow.coupling.pore_pressure=1e5");
  ASSERT_TRUE(j.contains("flow")) << j.dump();
  for (const nlohmann::json& s : j["flow"]["coupling"]["states"]) {
    const double dv = (s["stress"][2].get<double>() - 1e5) / 2e10;
    EXPECT_NEAR(s["closure"]["mean"].get<double>() / dv, 1.0, 1e-6) << s["stress"][2];
    EXPECT_NEAR(s["principal"][0].get<double>() / (std::pow(1e-4 - dv, 3) / 12.0), 1.0, 1e-6) << s["stress"][2];
  }
}

// Two-way (cases/flow/coupled_two_way.toml): water at 0.3 and 0.1 MPa on x- and x+; the pressure is linear
// along each joint, its mean 0.2 MPa, so each rigid-walled joint closes by (1 MPa - 0.2 MPa) / kn = 4e-5 m and
// k = (6e-5)^3 / 12 = 1.8e-14 m^2. The iteration converges (tolerance 1e-6 on the aperture change) in at least
// two rounds; from a uniform 0.6 MPa start it reaches the same k to 1e-5 (a few times the aperture tolerance,
// tripled by the cube). Too few rounds is an error naming the fracture, with status numerical_failure.
TEST(FlowCases, CoupledTwoWayConvergesFromAnyStart) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_two_way";
  const nlohmann::json a = run("run", "coupled_two_way.toml", out);
  ASSERT_TRUE(a.contains("flow")) << a.dump();
  const nlohmann::json& s = a["flow"]["coupling"]["states"][0];
  EXPECT_NEAR(s["closure"]["mean"].get<double>() / 4e-5, 1.0, 1e-6);
  EXPECT_NEAR(s["principal"][0].get<double>() / 1.8e-14, 1.0, 1e-5);
  EXPECT_GE(s["iterations"].get<int>(), 2);
  EXPECT_LE(s["aperture_change"].get<double>(), 1e-6);
  EXPECT_GT(s["inflow"].get<double>(), 0.0);
  const nlohmann::json b = run("run", "coupled_two_way.toml", out,
                               "--set 'flow.coupling.start=\"uniform\"' --set flow.coupling.pore_pressure=6e5");
  ASSERT_TRUE(b.contains("flow")) << b.dump();
  const nlohmann::json& t = b["flow"]["coupling"]["states"][0];
  EXPECT_NEAR(t["principal"][0].get<double>() / s["principal"][0].get<double>(), 1.0, 1e-5);

  fs::remove_all(out);
  const std::string cmd = std::string(TALUS_BINARY_DIR) + "/bin/talus run " + TALUS_SOURCE_DIR +
      "/cases/flow/coupled_two_way.toml --quiet --out " + out.string() +
      " --set flow.coupling.max_iterations=2 --set flow.coupling.tolerance=1e-12 > /dev/null 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  std::ifstream in(out / "summary.json");
  nlohmann::json e;
  in >> e;
  EXPECT_EQ(e["status"], "numerical_failure");
  const std::string msg = e["error"].get<std::string>();
  EXPECT_NE(msg.find("did not converge in 2 iterations"), std::string::npos) << msg;
  EXPECT_NE(msg.find("on fracture "), std::string::npos) << msg;
  EXPECT_NE(msg.find("stress state 0"), std::string::npos) << msg;
}

// The stress-ratio study (cases/flow/stress_ratio_study.toml): three orthogonal sets, r = sigma_x / sigma_y from
// 1 to 5 at a mean of 5 MPa. Each set closes by its normal stress / kn, so at every state k_xx = (b_y^3 +
// b_z^3) / 12, k_yy = (b_x^3 + b_z^3) / 12, k_zz = (b_x^3 + b_y^3) / 12 (s = 1 m) with b_i = b0 - sigma_i / kn.
// Tolerance 1e-3: diagonal neighbours, which touch along an edge only, overlap there as the joints close and
// their edge-edge point contacts carry a little of the load, so the joints close a little less than sigma / kn:
// k is 1.6e-4 to 4.9e-4 above the closed form (measured). One network, one symbolic analysis, one numeric
// factorisation per state.
TEST(FlowCases, StressRatioStudyFollowsSnowWithClosedJoints) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_ratio_study";
  const nlohmann::json j = run("run", "stress_ratio_study.toml", out);
  ASSERT_TRUE(j.contains("flow")) << j.dump();
  const nlohmann::json& c = j["flow"]["coupling"];
  ASSERT_EQ(c["states"].size(), 6u);
  EXPECT_EQ(c["network_builds"].get<int>(), 1);
  EXPECT_EQ(c["systems"]["analyses"].get<int>(), 1);
  EXPECT_EQ(c["systems"]["tensor_factorisations"].get<int>(), 6);
  for (const nlohmann::json& s : c["states"]) {
    const double r = s["ratio"].get<double>();
    const double sigma[3] = {2 * 5e6 * r / (1 + r), 2 * 5e6 / (1 + r), 5e6};
    double b3[3];
    for (int i = 0; i < 3; ++i) b3[i] = std::pow(1e-4 - sigma[i] / 1e11, 3);
    const double k[3] = {(b3[1] + b3[2]) / 12, (b3[0] + b3[2]) / 12, (b3[0] + b3[1]) / 12};
    const nlohmann::json& K = s["tensor"]["symmetric"];
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(K[i][i].get<double>() / k[i], 1.0, 1e-3) << "r = " << r << " axis " << i;
      for (int m = 0; m < 3; ++m) {
        if (m == i) continue;
        // The off-diagonal terms come from what the relaxation leaves unbalanced (force ratio 1e-7): measured
        // up to 4.5e-6 of the diagonal with the default elastic-first start (below 1e-6 with gravity at once),
        // bounded here by 2e-5, a fiftieth of the closed-form tolerance of the diagonal above.
        EXPECT_NEAR(K[i][m].get<double>() / k[i], 0.0, 2e-5) << "r = " << r;
      }
    }
    EXPECT_EQ(s["joints"]["sliding"].get<int>(), 0);
    EXPECT_EQ(s["at_residual"].get<int>(), 0);
  }
  std::ifstream csv(out / "flow_coupling.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 1 + 6);
  EXPECT_TRUE(fs::exists(out / "flow_coupling_k_ratio.png"));
  EXPECT_LT(j["timing"]["total_s"].get<double>(), 120.0);
}

// A study checkpoints after every state; --restart from it keeps the finished states and runs the rest (here
// none: the checkpoint of the last state), with the same table.
TEST(FlowCases, CoupledStudyRestartsFromItsCheckpoint) {
  const fs::path out = fs::temp_directory_path() / "talus_flow_case_coupled_restart";
  const nlohmann::json a = run("run", "coupled_joints.toml", out);
  ASSERT_TRUE(a.contains("flow")) << a.dump();
  EXPECT_EQ(a["checkpoint"]["written"].get<int>(), 3);
  const fs::path saved = fs::temp_directory_path() / "talus_flow_case_coupled_restart.h5";
  fs::copy_file(out / "checkpoint.h5", saved, fs::copy_options::overwrite_existing);
  const nlohmann::json b = run("run", "coupled_joints.toml", out, "--restart " + saved.string());
  ASSERT_TRUE(b.contains("flow")) << b.dump();
  EXPECT_EQ(b["restart"]["state"].get<int>(), 3);
  ASSERT_EQ(b["flow"]["coupling"]["states"].size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(b["flow"]["coupling"]["states"][i]["principal"], a["flow"]["coupling"]["states"][i]["principal"]) << i;
  fs::remove(saved);
}
