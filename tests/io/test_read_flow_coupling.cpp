// Case reader of [flow.coupling] (io/read_flow.cpp): the stress states it builds, and errors that name the
// file, the line and the key.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/case.hpp"

namespace talus::io {
namespace {

const char* kBase = R"(
[case]
name = "c"
stages = ["cut", "flow"]
[domain]
type = "box"
min = [0.0, 0.0, 0.0]
max = [2.0, 2.0, 2.0]
[[joint_set]]
dip = 0.0
dip_direction = 0.0
spacing = 1.0
[flow]
)";

Case load(const std::string& extra) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("talus_test_read_coupling_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / "case.toml";
  std::ofstream(p) << kBase << extra;
  return load_case(p.string());
}

/// The message of the InputError that loading `extra` throws ("" if none).
std::string error_of(const std::string& extra) {
  try {
    load(extra);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// r = sigma_x / sigma_y at mean m: sigma_x = 2 m r / (1 + r), sigma_y = 2 m / (1 + r); vertical defaults to m.
TEST(ReadFlowCoupling, StatesInOrder) {
  const Case c = load(
      "[flow.coupling]\nisotropic = [1e6]\nratios = [1.0, 3.0]\nmean = 2e6\n"
      "[[flow.coupling.state]]\nstress = [1.0, 2.0, 3.0]\n");
  const flow::CouplingSettings& k = c.flow.coupling;
  ASSERT_TRUE(k.present);
  EXPECT_EQ(k.mode, "one-way");
  ASSERT_EQ(k.states.size(), 4u);
  EXPECT_EQ(k.states[0].kind, "isotropic");
  EXPECT_EQ(k.states[0].stress, Vec3::Constant(1e6));
  EXPECT_EQ(k.states[1].stress, Vec3(2e6, 2e6, 2e6));
  EXPECT_DOUBLE_EQ(k.states[2].stress.x(), 3e6);
  EXPECT_DOUBLE_EQ(k.states[2].stress.y(), 1e6);
  EXPECT_DOUBLE_EQ(k.states[2].stress.z(), 2e6);
  EXPECT_DOUBLE_EQ(k.states[2].ratio, 3.0);
  EXPECT_EQ(k.states[3].kind, "state");
  EXPECT_EQ(k.states[3].stress, Vec3(1, 2, 3));
}

TEST(ReadFlowCoupling, ErrorsNameTheKey) {
  const std::string mean = error_of("[flow.coupling]\nmean = 1e6\n");
  EXPECT_NE(mean.find("case.toml"), std::string::npos) << mean;
  EXPECT_NE(mean.find("flow.coupling.mean"), std::string::npos) << mean;
  EXPECT_NE(mean.find("ratios"), std::string::npos) << mean;
  const std::string two_way = error_of("[flow.coupling]\nmode = \"two-way\"\n");
  EXPECT_NE(two_way.find("flow.coupling.mode"), std::string::npos) << two_way;
  EXPECT_NE(two_way.find("[[flow.boundary]]"), std::string::npos) << two_way;
  const std::string negative = error_of("[flow.coupling]\n[[flow.coupling.state]]\nstress = [1.0, -2.0, 3.0]\n");
  EXPECT_NE(negative.find("stress"), std::string::npos) << negative;
  EXPECT_NE(negative.find(">= 0"), std::string::npos) << negative;
  const std::string mode = error_of("[flow.coupling]\nmode = \"both\"\n");
  EXPECT_NE(mode.find("flow.coupling.mode"), std::string::npos) << mode;
  const std::string unknown = error_of("[flow.coupling]\nratio = [1.0]\n");
  EXPECT_NE(unknown.find("ratio"), std::string::npos) << unknown;
  const std::string relax = error_of("[flow.coupling]\nrelaxation = 0.0\n");
  EXPECT_NE(relax.find("flow.coupling.relaxation"), std::string::npos) << relax;
}

}  // namespace talus::io
