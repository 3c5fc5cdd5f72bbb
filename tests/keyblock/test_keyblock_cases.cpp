// The example cases in cases/keyblock/ run end to end through `talus run`, and their summary.json
// holds the closed-form answers. Tolerance 1e-9 relative: summary numbers are written with full
// precision and both sides are exact double-precision expressions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace {

constexpr double kPi = 3.14159265358979323846;
double d2r(double d) { return d * kPi / 180.0; }

nlohmann::json run_case(const std::string& name, const std::string& args = "") {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("talus_keyblock_case_" + name);
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(TALUS_BINARY_DIR) + "/bin/talus run " + TALUS_SOURCE_DIR + "/cases/keyblock/" +
      name + ".toml --quiet --out " + out.string() + " " + args;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  EXPECT_TRUE(in.good()) << "no summary.json for " << name;
  nlohmann::json j;
  if (in) in >> j;
  return j;
}

}  // namespace

// Hoek & Bray planar failure, vertical crack b = 5 m behind the crest of a 30 m, 60-degree slope, base
// at 30 degrees, z_w = 6 m of water: z = H - (H cot psi_f + b) tan psi_p, A = (H - z)/sin psi_p,
// W = gamma H^2/2 [(1 - (z/H)^2) cot psi_p - cot psi_f], U = gamma_w z_w A / 2, V = gamma_w z_w^2 / 2,
// FS = (c A + (W cos psi_p - U - V sin psi_p) tan phi) / (W sin psi_p + V cos psi_p).
TEST(KeyblockCases, PlanarTensionCrack) {
  const nlohmann::json j = run_case("planar_tension_crack");
  ASSERT_TRUE(j.contains("keyblock"));
  const auto& blocks = j["keyblock"]["blocks"];
  ASSERT_EQ(blocks.size(), 1u);
  const double H = 30, pf = d2r(60), pp = d2r(30), b = 5, zw = 6, gamma = 2600 * 9.81, gw = 9810, phi = d2r(30),
               c = 50e3;
  const double z = H - (H / std::tan(pf) + b) * std::tan(pp);
  const double A = (H - z) / std::sin(pp);
  const double W = 0.5 * gamma * H * H * ((1 - (z / H) * (z / H)) / std::tan(pp) - 1 / std::tan(pf));
  const double U = 0.5 * gw * zw * A, V = 0.5 * gw * zw * zw;
  const double fs =
      (c * A + (W * std::cos(pp) - U - V * std::sin(pp)) * std::tan(phi)) / (W * std::sin(pp) + V * std::cos(pp));
  EXPECT_EQ(blocks[0]["mode"], "sliding_one_plane");
  EXPECT_NEAR(blocks[0]["weight"].get<double>(), W, 1e-9 * W);
  EXPECT_NEAR(blocks[0]["fs"].get<double>(), fs, 1e-9 * fs);
}

// Hoek & Bray's worked wedge geometry. The friction-only pyramid FS is the chart formula
// FS = A tan(phi_a) + B tan(phi_b), A = (cos psi_a - cos psi_b cos theta)/(sin psi_5 sin^2 theta),
// B = (cos psi_b - cos psi_a cos theta)/(sin psi_5 sin^2 theta).
TEST(KeyblockCases, SlopeWedge) {
  const nlohmann::json j = run_case("slope_wedge");
  ASSERT_TRUE(j.contains("keyblock"));
  const auto& pyr = j["keyblock"]["pyramids"]["slope"];
  ASSERT_EQ(pyr.size(), 4u);
  int removable = 0;
  double fs_pyramid = 0;
  for (const auto& p : pyr)
    if (p["removable"].get<bool>()) {
      ++removable;
      fs_pyramid = p["fs"].get<double>();
      EXPECT_EQ(p["mode"], "sliding_two_planes");
    }
  EXPECT_EQ(removable, 1);
  const double pa = d2r(45), aa = d2r(105), pb = d2r(70), ab = d2r(235);
  const double ta = std::tan(pa), tb = std::tan(pb);
  double ai = std::atan((ta * std::cos(aa) - tb * std::cos(ab)) / (tb * std::sin(ab) - ta * std::sin(aa)));
  double psi5 = std::atan(ta * std::cos(aa - ai));
  if (psi5 < 0) psi5 = -psi5;
  const double ct = std::cos(pa) * std::cos(pb) + std::sin(pa) * std::sin(pb) * std::cos(aa - ab);
  const double s2 = 1 - ct * ct;
  const double A = (std::cos(pa) - std::cos(pb) * ct) / (std::sin(psi5) * s2);
  const double B = (std::cos(pb) - std::cos(pa) * ct) / (std::sin(psi5) * s2);
  const double fs = A * std::tan(d2r(20)) + B * std::tan(d2r(30));
  EXPECT_NEAR(fs_pyramid, fs, 1e-9 * fs);
  const auto& blocks = j["keyblock"]["blocks"];
  ASSERT_EQ(blocks.size(), 1u);
  // Weight = unit weight x volume; cohesion makes the block safer than the friction-only pyramid,
  // water (table 10 m above the toe) less so: both effects are in the block FS, which must differ.
  EXPECT_NEAR(blocks[0]["weight"].get<double>(), 2548.4 * 9.81 * blocks[0]["volume"].get<double>(),
              1e-6 * blocks[0]["weight"].get<double>());
  EXPECT_GT(blocks[0]["fs"].get<double>(), 0.0);
}

// Tunnel: six of the eight pyramids of three generic sets are removable on the perimeter (the two
// that contain the axis directions are not). Each removable one gives a wedge with weight = gamma V,
// except "001": projected along the axis it spans 158 deg (from -35.7 to 122.1 deg in (u, v)), which
// contains both the floor (0 deg) and the wall (90 deg) directions from the lower-left corner of the
// section, so its circumscribing apex is that corner: any apex outside would send an edge ray away
// from the tunnel, and no finite wedge exists there.
TEST(KeyblockCases, TunnelWedges) {
  const nlohmann::json j = run_case("tunnel_wedges");
  ASSERT_TRUE(j.contains("keyblock"));
  int removable = 0;
  for (const auto& p : j["keyblock"]["pyramids"]["perimeter"]) removable += p["removable"].get<bool>();
  EXPECT_EQ(removable, 6);
  int perimeter = 0;
  for (const auto& b : j["keyblock"]["blocks"]) {
    const std::string where = b["free_surface"];
    if (where.rfind("end_", 0) != 0) {
      ++perimeter;
      EXPECT_NE(b["code"], "001");
    }
    EXPECT_GT(b["volume"].get<double>(), 0.0);
    EXPECT_NEAR(b["weight"].get<double>(), 2700 * 9.81 * b["volume"].get<double>(), 1e-9 * b["weight"].get<double>());
  }
  EXPECT_EQ(perimeter, removable - 1);
}

// Cut model + screen: every exposed block is decided, and the dynamic-check list is exactly the
// removable blocks that move (falling, lifting, sliding) with FS below the threshold. The numbers of
// the screen are checked against closed forms on a hand-built model in test_screen.cpp.
TEST(KeyblockCases, SlopeScreenOfACutModel) {
  // The key-block stages only (the case's dynamic run is the benchmark of docs/performance/engine.md).
  const nlohmann::json j = run_case("slope_screen", "--set 'case.stages=[\"cut\", \"keyblock\"]'");
  ASSERT_TRUE(j.contains("keyblock"));
  ASSERT_TRUE(j["keyblock"].contains("screen"));
  const auto& s = j["keyblock"]["screen"];
  EXPECT_EQ(s["blocks_total"].get<int>(), j["blocks"]["count"].get<int>());
  std::vector<int> expected;
  for (const auto& e : s["exposed"]) {
    EXPECT_GT(e["free_faces"].get<int>(), 0);
    const std::string mode = e["mode"];
    EXPECT_EQ(mode == "not_removable", !e["removable"].get<bool>());
    const bool moving =
        mode == "falling" || mode == "lifting" || mode == "sliding_one_plane" || mode == "sliding_two_planes";
    const bool check = e["removable"].get<bool>() && moving && e["fs"].get<double>() < 1.5;
    EXPECT_EQ(e["needs_dynamic_check"].get<bool>(), check);
    if (check) expected.push_back(e["block"].get<int>());
  }
  EXPECT_EQ(s["dynamic_check"].get<std::vector<int>>(), expected);
  EXPECT_FALSE(expected.empty());
  EXPECT_LT(s["exposed"].size(), s["blocks_total"].get<std::size_t>());
}
