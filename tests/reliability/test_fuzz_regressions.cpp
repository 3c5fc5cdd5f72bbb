// Replays the fuzz targets (fuzz/*.hpp, the same code libFuzzer runs) on every committed seed
// (fuzz/corpus/<target>/) and on every input a fuzzer ever failed on (tests/reliability/fuzz_inputs/
// <target>/), in the normal GCC build. A broken invariant throws here instead of aborting, so it fails
// the test and names the input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "case_parser.hpp"
#include "contact.hpp"
#include "cutter.hpp"
#include "flow.hpp"
#include "polyhedron.hpp"

namespace fs = std::filesystem;

namespace {

struct InvariantViolation {
  std::string message;
};

[[noreturn]] void throw_violation(const std::string& message) { throw InvariantViolation{message}; }

using Target = int (*)(const std::uint8_t*, std::size_t);

/// Inputs of `target`: its seeds (fuzz/corpus/<target>/) and the inputs of every finding, all fixed
/// (fuzz_inputs/<target>/; docs/reliability.md, "Findings").
std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> files;
  for (const fs::path& dir : {fs::path(TALUS_REPO_DIR "/fuzz/corpus") / target,
                              fs::path(TALUS_REPO_DIR "/tests/reliability/fuzz_inputs") / target}) {
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Runs every input through `run`; returns how many ran. Fails the test on any broken invariant.
std::size_t replay(const std::string& target, Target run) {
  talus::fuzz::failure_handler = throw_violation;
  std::size_t n = 0;
  for (const auto& f : inputs(target)) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const InvariantViolation& v) {
      ADD_FAILURE() << f << ": " << v.message;
    }
    ++n;
  }
  talus::fuzz::failure_handler = nullptr;
  return n;
}

}  // namespace

// The counts are the committed seeds plus the inputs of the findings (at least): an empty replay, or one
// that lost a finding's input, would test less than it claims.
TEST(FuzzRegressions, CaseParserInputsOnlyEverThrowInputError) {
  EXPECT_GE(replay("case_parser", talus::fuzz::run_case_parser), 16u);
}
// Polyhedron: 9 seeds and the inputs of findings 1-3 and 11.
TEST(FuzzRegressions, PolyhedronInputsGiveInputErrorOrValidBlocks) {
  EXPECT_GE(replay("polyhedron", talus::fuzz::run_polyhedron), 15u);
}
TEST(FuzzRegressions, CutterInputsConserveVolumeWithValidBlocks) {
  EXPECT_GE(replay("cutter", talus::fuzz::run_cutter), 8u);
}
// Contact: 3 seeds and the inputs of findings 8, 12 and 16 (libccd's EPA looped on the first two; a hang
// here ends at the CTest timeout).
TEST(FuzzRegressions, ContactInputsGiveFiniteManifolds) { EXPECT_GE(replay("contact", talus::fuzz::run_contact), 6u); }
TEST(FuzzRegressions, FlowInputsGiveTracesOnTheirPlanesAndBalancedFlow) {
  EXPECT_GE(replay("flow", talus::fuzz::run_flow), 5u);
}

// The checks themselves must be able to fail: a polyhedron with a face turned inside out is reported.
TEST(FuzzRegressions, PolyhedronCheckRejectsAnInvalidBlock) {
  talus::fuzz::failure_handler = throw_violation;
  talus::blocks::Polyhedron box = talus::blocks::Polyhedron::box(talus::Vec3::Zero(), talus::Vec3::Ones());
  box.faces()[0].plane.normal = -box.faces()[0].plane.normal;
  box.faces()[0].plane.offset = -box.faces()[0].plane.offset;
  EXPECT_THROW(talus::fuzz::polyhedron_detail::check(box, 1e-9, "test"), InvariantViolation);
  talus::fuzz::failure_handler = nullptr;
}

// Finding 1, fixed (blocks/polyhedron.cpp, Polyhedron::from_points): points spread over 1e300 m. The hull
// volume overflows to infinity (1e300^3) and from_points returns an empty polyhedron instead of a block
// or an InputError. Expected: an InputError naming the coordinate range (or a valid block).
TEST(FuzzRegressions, FromPointsOverflowingVolumeIsRefused) {
  const std::vector<talus::Vec3> pts = {
      {1e300, 0, 0}, {0, 1e300, 0}, {0, 0, 1e300}, {0, 0, 0}, {1e-300, 1e-300, 1e-300}};
  try {
    const talus::blocks::Polyhedron p = talus::blocks::Polyhedron::from_points(pts, 1e-9);
    EXPECT_FALSE(p.empty());
    EXPECT_TRUE(std::isfinite(p.volume()));
  } catch (const talus::InputError&) {}
}

// Finding 2, fixed (blocks/polyhedron.cpp, Polyhedron::from_points): two input points exactly `tolerance`
// apart, (0, 1, 0) and (-1e-9, 1, 0) with tolerance 1e-9, both used to become hull vertices, which
// validate(1e-9) then rejected ("vertices 2 and 3 coincide"). from_points now merges points within the
// tolerance, the same test validate() applies; merged, every point has x = 0, so the set is flat and the
// answer is an InputError. Either outcome below is consistent; a block that validate() rejects is not.
TEST(FuzzRegressions, FromPointsMergesPointsExactlyToleranceApart) {
  const std::vector<talus::Vec3> pts = {{0, 0, 0}, {0, 0, 1},     {0, 1, 0}, {0, 1, -8.375},
                                        {0, 0, 1}, {-1e-9, 1, 0}, {0, 0, 1}, {0, -12.5, 118.1875}};
  try {
    const talus::blocks::Polyhedron p = talus::blocks::Polyhedron::from_points(pts, 1e-9);
    EXPECT_EQ(p.validate(1e-9), "");
  } catch (const talus::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos) << e.what();
  }
}

// Finding 3, fixed (blocks/polyhedron.cpp, from_points and from_halfspaces): input that is flat within the
// tolerance but not exactly flat. (0,0,0), (-1e-9,3,3) and (1.25e-8,-37.5,-37.5) are collinear within
// ~1e-8 m, so the hull with (1,-12.5,4.625) is a needle-thin sliver: from_points returns a block whose
// volume() is <= 0 instead of the documented InputError ("points are coplanar"). The half-space set
// below bounds a region flat within 1e-12 m and from_halfspaces likewise returns volume <= 0.
// Expected: InputError, or a block of positive volume that validate() accepts.
TEST(FuzzRegressions, FromPointsFlatWithinToleranceIsRefused) {
  const std::vector<talus::Vec3> pts = {
      {-1e-09, 3.0, 3.0}, {0.0, 0.0, 0.0}, {1.0, -12.5, 4.625}, {0.0, 0.0, 0.0}, {1.2500000000000001e-08, -37.5, -37.5},
      {-1e-09, 3.0, 3.0}};
  try {
    const talus::blocks::Polyhedron p = talus::blocks::Polyhedron::from_points(pts, 1e-9);
    EXPECT_GT(p.volume(), 0.0);
    EXPECT_EQ(p.validate(1e-9), "");
  } catch (const talus::InputError&) {}
}

TEST(FuzzRegressions, FromHalfspacesFlatRegionIsRefused) {
  const auto plane = [](talus::Vec3 n, double d) { return talus::blocks::Plane{n, d}; };
  const std::vector<talus::blocks::Plane> planes = {
      plane({3.0, 0.0, 0.0}, 1.0),     plane({-1.0, 0.0, 0.0}, 3.0),        plane({3.0, 3.0, -12.375}, 1.0),
      plane({0.0, 3.0, 3.0}, 9.125),   plane({-12.5, -12.5, -12.5}, -12.5), plane({9.125, 9.125, 9.125}, 9.125),
      plane({9.125, 9.125, 0.0}, 3.0), plane({-12.375, -11.875, 1.0}, 0.0)};
  try {
    const talus::blocks::Polyhedron p = talus::blocks::Polyhedron::from_halfspaces(planes, 1e-12);
    EXPECT_GT(p.volume(), 0.0);
    EXPECT_EQ(p.validate(1e-12), "");
  } catch (const talus::InputError&) {}
}
