// The flow rows of the bad-input table (docs/reliability.md, "Flow"): each runs the built `talus flow`
// on a hostile case and checks the exit code, the file:line:key message, and that a refused case leaves
// no results file and no temporary.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/run_talus.hpp"

namespace fs = std::filesystem;

namespace {

/// A 10 m cube with one vertical persistent fracture x-y and the given [flow] text.
std::string flow_case(const std::string& flow, const std::string& fracture_extra = "") {
  return "[case]\nstages = [\"flow\"]\n[domain]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [10.0, 10.0, 10.0]\n"
         "[[fracture]]\ncenter = [5.0, 5.0, 5.0]\nradius = inf\ndip = 90.0\ndip_direction = 0.0\n" +
      fracture_extra + flow;
}
const std::string kFaces =
    "[[flow.boundary]]\nface = \"x-\"\nhead = 1.0\n[[flow.boundary]]\nface = \"x+\"\nhead = 0.0\n";

struct Row {
  const char* name;
  std::string toml;
  std::string csv;  ///< written as apertures.csv when not empty
  int code;
  std::vector<std::string> message;
};
void PrintTo(const Row& r, std::ostream* os) { *os << r.name; }

class FlowBadCase : public ::testing::TestWithParam<Row> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
        ("talus_flow_bad_" + std::string(GetParam().name) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(FlowBadCase, ExitCodeMessageAndNoResults) {
  const Row& row = GetParam();
  std::ofstream(dir_ / (std::string(row.name) + ".toml")) << row.toml;
  if (!row.csv.empty()) std::ofstream(dir_ / "apertures.csv") << row.csv;
  const auto r =
      talus::testing::run_talus(dir_, TALUS_EXE, std::string("flow ") + row.name + ".toml --out out --quiet", 60);
  EXPECT_EQ(r.code, row.code) << r.err;
  for (const auto& piece : row.message)
    EXPECT_NE(r.err.find(piece), std::string::npos) << "missing '" << piece << "' in: " << r.err;
  if (row.code != 0) {
    EXPECT_FALSE(fs::exists(dir_ / "out/results.h5"));
    for (const auto& e : fs::recursive_directory_iterator(dir_)) EXPECT_NE(e.path().extension(), ".tmp");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, FlowBadCase,
    ::testing::Values(
        Row{"no_pressure_faces",
            flow_case("[flow]\n"),
            "",
            2,
            {"no_pressure_faces.toml:12: key 'flow.boundary': no pressure faces"}},
        Row{"one_face",
            flow_case("[flow]\n[[flow.boundary]]\nface = \"x-\"\nhead = 1.0\n"),
            "",
            2,
            {"one_face.toml:14: key 'flow.boundary[0].face'", "at least two faces"}},
        Row{"same_face_twice",
            flow_case("[flow]\n" + kFaces + "[[flow.boundary]]\nface = \"x-\"\nhead = 3.0\n"),
            "",
            2,
            {"key 'flow.boundary[2].face'", "has a condition already"}},
        Row{"head_and_pressure",
            flow_case("[flow]\n[[flow.boundary]]\nface = \"x-\"\nhead = 1.0\npressure = 2.0\n"),
            "",
            2,
            {"key 'flow.boundary[0].head'", "exactly one of head [m] or pressure [Pa]"}},
        Row{"zero_aperture",
            flow_case("[flow]\n[flow.aperture]\nmodel = \"constant\"\nvalue = 0.0\n" + kFaces),
            "",
            2,
            {"zero_aperture.toml:15: key 'flow.aperture.value'", "> 0"}},
        Row{"negative_aperture",
            flow_case("[flow]\n" + kFaces, "aperture = -1e-4\n"),
            "",
            2,
            {"negative_aperture.toml:12: key 'fracture[0].aperture'", "> 0"}},
        Row{"csv_broken_row",
            flow_case("[flow]\n[flow.aperture]\nmodel = \"csv\"\nfile = \"apertures.csv\"\n" + kFaces),
            "fracture,aperture\n0,1e-4\n0,abc\n",
            2,
            {"apertures.csv:3: key 'aperture': expected a number, got \"abc\""}},
        Row{"csv_missing_cell",
            flow_case("[flow]\n[flow.aperture]\nmodel = \"csv\"\nfile = \"apertures.csv\"\n" + kFaces),
            "fracture,aperture\n0\n",
            2,
            {"apertures.csv:2:", "expected 2 cells as in the header, got 1"}},
        Row{"csv_unknown_fracture",
            flow_case("[flow]\n[flow.aperture]\nmodel = \"csv\"\nfile = \"apertures.csv\"\n" + kFaces),
            "fracture,aperture\n7,1e-4\n",
            2,
            {"apertures.csv:2: key 'fracture': fracture 7 does not exist: the model has 1"}},
        Row{"csv_no_header",
            flow_case("[flow]\n[flow.aperture]\nmodel = \"csv\"\nfile = \"apertures.csv\"\n" + kFaces),
            "id,b\n0,1e-4\n",
            2,
            {"apertures.csv:1:", "header naming the columns fracture, aperture"}},
        Row{"csv_missing_file",
            flow_case("[flow]\n[flow.aperture]\nmodel = \"csv\"\nfile = \"nowhere.csv\"\n" + kFaces),
            "",
            2,
            {"key 'flow.aperture.file'", "cannot open aperture file"}},
        Row{"unknown_flow_key",
            flow_case("[flow]\nviscosityy = 1e-3\n" + kFaces),
            "",
            2,
            {"'flow.viscosityy'", "unknown key"}},
        Row{"bad_discretisation",
            flow_case("[flow]\ndiscretisation = \"fem\"\n" + kFaces),
            "",
            2,
            {"key 'flow.discretisation'"}},
        Row{"negative_viscosity",
            flow_case("[flow]\nviscosity = -1.0\n" + kFaces),
            "",
            2,
            {"key 'flow.viscosity'", "> 0"}},
        Row{"not_a_box",
            "[case]\nstages = [\"flow\"]\n[domain]\ntype = \"slope\"\nmin = [0.0, 0.0, 0.0]\nmax = [10.0, 10.0, 10.0]\n"
            "face_point = [5.0, 5.0, 5.0]\n[flow]\n" +
                kFaces,
            "",
            2,
            {"key 'flow.discretisation'", "needs a [domain] of type \"box\""}},
        // Not bad input: a network that does not percolate is a result (no flow), with a warning.
        Row{"does_not_percolate",
            flow_case(
                "[flow]\n[[flow.boundary]]\nface = \"y-\"\nhead = 1.0\n[[flow.boundary]]\nface = \"y+\"\nhead = 0.0\n"),
            "",
            0,
            {"warning: flow: no flow: no cluster of the network connects faces of different head"}}));

}  // namespace
