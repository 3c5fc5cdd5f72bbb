// results.h5 / results.xdmf: every dataset written is read back and compared with values derived here
// from the input model; every dataset the XDMF file references must exist with the stated shape.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/hdf5.hpp"
#include "io/results.hpp"

namespace fs = std::filesystem;
using namespace talus;
using namespace talus::io;

#include "support/run_talus.hpp"

namespace {

// Exact arithmetic on unit boxes: coordinates, areas and volumes are small integers or halves, so the
// only error is the rounding of the mass-property sums; 1e-12 is far above it and far below any error.
constexpr double kTol = 1e-12;

fs::path fresh_dir(const std::string& name) { return talus::testing::fresh_dir("test_results_" + name); }
using talus::testing::slurp;

// Two unit boxes side by side, [0,1]^3 and [1,2]x[0,1]^2, split by the persistent fracture x = 1
// (joint set 0); the shared faces carry fracture 0 with a fracture fraction of 0.25.
blocks::Model two_boxes() {
  blocks::Model m;
  m.blocks.push_back(blocks::Polyhedron::box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  m.blocks.push_back(blocks::Polyhedron::box(Vec3(1, 0, 0), Vec3(2, 1, 1)));
  for (auto& b : m.blocks)
    for (auto& f : b.faces())
      if (std::abs(std::abs(f.plane.normal.x()) - 1) < kTol && std::abs(std::abs(f.plane.offset) - 1) < kTol) {
        f.origin = blocks::FaceOrigin::Fracture;
        f.fracture = 0;
        f.fracture_fraction = 0.25;
      }
  blocks::Fracture fr;
  fr.id = 0;
  fr.joint_set = 0;
  fr.plane.normal = Vec3::UnitX();
  fr.plane.offset = 1.0;
  fr.center = Vec3(1, 0.5, 0.5);
  m.fractures.push_back(fr);
  m.stats.sliver_blocks = {1};
  return m;
}

struct XdmfItem {
  h5::Dims dims;
  std::string path;
};

// Every <DataItem Dimensions="..." ... Format="HDF">results.h5:/path</DataItem> in the file.
std::vector<XdmfItem> xdmf_items(const std::string& xml) {
  std::vector<XdmfItem> out;
  const std::regex item(R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*Format="HDF">results\.h5:([^<]+)</DataItem>)re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it) {
    XdmfItem x;
    std::istringstream d((*it)[1].str());
    for (std::size_t n; d >> n;) x.dims.push_back(n);
    x.path = (*it)[2].str();
    out.push_back(x);
  }
  return out;
}

// Checks every referenced dataset against the .h5 file; returns how many were checked.
std::size_t check_xdmf_against_h5(const fs::path& dir) {
  const std::string xml = slurp(dir / "results.xdmf");
  const auto items = xdmf_items(xml);
  // Every DataItem in the file must be an HDF reference that the regex understood.
  const std::regex any_item("<DataItem");
  EXPECT_EQ(static_cast<std::size_t>(
                std::distance(std::sregex_iterator(xml.begin(), xml.end(), any_item), std::sregex_iterator())),
            items.size());
  h5::File f = h5::File::open(dir / "results.h5");
  for (const auto& x : items) {
    const std::string rel = x.path.substr(1);
    EXPECT_TRUE(f.exists(rel)) << x.path;
    if (f.exists(rel)) {
      EXPECT_EQ(f.dims(rel), x.dims) << x.path;
    }
  }
  return items.size();
}

}  // namespace

TEST(Hdf5, RoundTripDatasetsAndAttributes) {
  const fs::path dir = fresh_dir("roundtrip");
  const std::vector<double> d = {1.5, -2.25, 1e300, 0.0, 3.0, 6.0};
  const std::vector<std::int32_t> i32 = {-7, 0, 2147483647};
  const std::vector<std::int64_t> i64 = {-9223372036854775807LL, 42};
  {
    h5::File f = h5::File::create(dir / "t.h5");
    f.write("a/b/doubles", std::span<const double>(d), {2, 3});
    f.write("ints32", std::span<const std::int32_t>(i32), {3});
    f.write("ints64", std::span<const std::int64_t>(i64), {2});
    f.write("empty", std::span<const double>(), {0, 3});
    f.set_attribute("pi", 3.141592653589793);
    f.set_attribute("n", std::int64_t{-12});
    f.set_attribute("name", "talus");
    f.set_attribute("blank", "");
    f.set_attribute("unit", "m", "a/b/doubles");
    EXPECT_THROW(f.write("bad", std::span<const double>(d), {4}), std::invalid_argument);
    f.close();
  }
  h5::File f = h5::File::open(dir / "t.h5");
  EXPECT_EQ(f.dims("a/b/doubles"), (h5::Dims{2, 3}));
  EXPECT_EQ(f.read_doubles("a/b/doubles"), d);
  EXPECT_EQ(f.open_group("a").open_group("b").read_doubles("doubles"), d);
  const auto r32 = f.read_ints("ints32");
  ASSERT_EQ(r32.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(r32[k], i32[k]);
  EXPECT_EQ(f.read_ints("ints64"), i64);
  EXPECT_EQ(f.dims("empty"), (h5::Dims{0, 3}));
  EXPECT_TRUE(f.read_doubles("empty").empty());
  EXPECT_EQ(f.attribute_double("pi"), 3.141592653589793);
  EXPECT_EQ(f.attribute_int("n"), -12);
  EXPECT_EQ(f.attribute_string("name"), "talus");
  EXPECT_EQ(f.attribute_string("blank"), "");
  EXPECT_EQ(f.attribute_string("unit", "a/b/doubles"), "m");
  EXPECT_TRUE(f.exists("a/b/doubles"));
  EXPECT_FALSE(f.exists("a/c/doubles"));
  EXPECT_EQ(f.members(), (std::vector<std::string>{"a", "empty", "ints32", "ints64"}));
  EXPECT_THROW(f.read_doubles("nope"), std::runtime_error);
  EXPECT_THROW(h5::File::open(dir / "missing.h5"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Results, ModelDatasetsReadBackAsWritten) {
  const fs::path dir = fresh_dir("model");
  const blocks::Model m = two_boxes();
  ResultsWriter w(dir, m, "two_boxes");
  EXPECT_FALSE(fs::exists(dir / "results.h5.tmp"));
  EXPECT_FALSE(fs::exists(dir / "results.xdmf.tmp"));
  h5::File f = h5::File::open(w.h5_path());
  EXPECT_EQ(f.attribute_string("case"), "two_boxes");
  EXPECT_EQ(f.attribute_int("block_count"), 2);
  EXPECT_EQ(f.attribute_int("face_count"), 12);

  // Vertices: block 0's then block 1's, in each polyhedron's order.
  const auto v = f.read_doubles("mesh/vertices");
  ASSERT_EQ(f.dims("mesh/vertices"), (h5::Dims{16, 3}));
  std::size_t k = 0;
  for (const auto& b : m.blocks)
    for (const Vec3& p : b.vertices())
      for (int c = 0; c < 3; ++c) EXPECT_EQ(v[k++], p[c]);

  // Topology: per face 3 (polygon), vertex count, global vertex ids = block offset + local id.
  const auto t = f.read_ints("mesh/topology");
  const auto fb = f.read_ints("mesh/face_block");
  ASSERT_EQ(fb.size(), 12u);
  std::size_t pos = 0, face = 0;
  for (std::size_t b = 0; b < 2; ++b)
    for (const auto& fc : m.blocks[b].faces()) {
      ASSERT_LT(pos + 1, t.size());
      EXPECT_EQ(t[pos], 3);
      EXPECT_EQ(t[pos + 1], static_cast<std::int64_t>(fc.loop.size()));
      for (std::size_t i = 0; i < fc.loop.size(); ++i)
        EXPECT_EQ(t[pos + 2 + i], static_cast<std::int64_t>(8 * b) + fc.loop[i]);
      EXPECT_EQ(fb[face], static_cast<std::int64_t>(b));
      pos += 2 + fc.loop.size();
      ++face;
    }
  EXPECT_EQ(pos, t.size());

  // Per-face data: exactly one face per block lies on x = 1 and carries fracture 0 of joint set 0.
  const auto js = f.read_ints("mesh/face_joint_set"), fr = f.read_ints("mesh/face_fracture"),
             og = f.read_ints("mesh/face_origin");
  const auto ff = f.read_doubles("mesh/face_fracture_fraction"), area = f.read_doubles("mesh/face_area");
  const auto fbv = f.read_doubles("mesh/face_block_volume"), fn = f.read_doubles("mesh/face_normal");
  int on_fracture = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_NEAR(area[i], 1.0, kTol);  // unit squares
    EXPECT_NEAR(fbv[i], 1.0, kTol);   // unit cubes
    EXPECT_NEAR(Vec3(fn[3 * i], fn[3 * i + 1], fn[3 * i + 2]).norm(), 1.0, kTol);
    if (fr[i] == 0) {
      ++on_fracture;
      EXPECT_EQ(js[i], 0);
      EXPECT_EQ(og[i], 2);
      EXPECT_EQ(ff[i], 0.25);
    } else {
      EXPECT_EQ(fr[i], -1);
      EXPECT_EQ(js[i], -1);
      EXPECT_EQ(og[i], 0);
    }
  }
  EXPECT_EQ(on_fracture, 2);

  // Per-block data.
  const auto vol = f.read_doubles("blocks/volume"), cen = f.read_doubles("blocks/centroid");
  EXPECT_NEAR(vol[0], 1.0, kTol);
  EXPECT_NEAR(vol[1], 1.0, kTol);
  const double expected_centroid[6] = {0.5, 0.5, 0.5, 1.5, 0.5, 0.5};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(cen[static_cast<std::size_t>(i)], expected_centroid[i], kTol);
  EXPECT_EQ(f.read_ints("blocks/face_count"), (std::vector<std::int64_t>{6, 6}));
  EXPECT_EQ(f.read_ints("blocks/sliver"), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(f.read_ints("blocks/vertex_offset"), (std::vector<std::int64_t>{0, 8, 16}));
  EXPECT_EQ(f.read_ints("blocks/face_offset"), (std::vector<std::int64_t>{0, 6, 12}));

  // Fractures: parameters, and the outline of the plane x = 1 clipped to the model bounds [0,2]x[0,1]^2,
  // which is the unit square {1} x [0,1]^2.
  EXPECT_EQ(f.read_doubles("fractures/offset"), (std::vector<double>{1.0}));
  EXPECT_EQ(f.read_doubles("fractures/normal"), (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(f.read_ints("fractures/joint_set"), (std::vector<std::int64_t>{0}));
  EXPECT_EQ(f.dims("fractures/outline/vertices"), (h5::Dims{4, 3}));
  const auto ov = f.read_doubles("fractures/outline/vertices");
  std::vector<Vec3> square;
  for (std::size_t i = 0; i < 4; ++i) {
    square.emplace_back(ov[3 * i], ov[3 * i + 1], ov[3 * i + 2]);
    EXPECT_NEAR(square.back().x(), 1.0, kTol);
  }
  Vec3 twice_area = Vec3::Zero();  // Newell: sum of p_i x p_{i+1} = 2 A n for a polygon in order
  for (std::size_t i = 0; i < 4; ++i) twice_area += square[i].cross(square[(i + 1) % 4]);
  EXPECT_NEAR(twice_area.norm(), 2.0, kTol);
  EXPECT_NEAR(twice_area.normalized().dot(Vec3::UnitX()), 1.0, kTol);  // counter-clockwise about the normal
  EXPECT_EQ(f.read_ints("fractures/outline/topology"), (std::vector<std::int64_t>{3, 4, 0, 1, 2, 3}));
  fs::remove_all(dir);
}

TEST(Results, XdmfReferencesExistingDatasetsWithStatedShapes) {
  const fs::path dir = fresh_dir("xdmf");
  ResultsWriter w(dir, two_boxes(), "two_boxes");
  // blocks grid: topology, geometry, 6 attributes; fractures grid: topology, geometry, 3 attributes.
  EXPECT_EQ(check_xdmf_against_h5(dir), 13u);
  const std::string xml = slurp(w.xdmf_path());
  EXPECT_NE(xml.find(R"(<Topology TopologyType="Mixed" NumberOfElements="12">)"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Attribute Name="block" AttributeType="Scalar" Center="Cell">)"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Attribute Name="joint_set" AttributeType="Scalar" Center="Cell">)"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Grid Name="fractures" GridType="Uniform">)"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Results, SnapshotsMoveBlocksRigidlyAndExpandFieldsToFaces) {
  const fs::path dir = fresh_dir("snap");
  const blocks::Model m = two_boxes();
  ResultsWriter w(dir, m, "two_boxes");
  // Block 0 lifted by 1 m; block 1 turned 90 degrees about z around its centroid (1.5, 0.5, 0.5).
  const double s = std::sqrt(0.5);
  const std::vector<double> cen = {0.5, 0.5, 1.5, 1.5, 0.5, 0.5};
  const std::vector<double> rot = {1, 0, 0, 0, s, 0, 0, s};
  w.add_snapshot(0.0, {}, {}, {});
  w.add_snapshot(0.25, cen, rot, {{"speed", "m/s", 1, {2.0, 3.0}}, {"velocity", "m/s", 3, {0, 0, 1, 0, 0, 0}}});
  EXPECT_EQ(w.snapshot_count(), 2u);
  EXPECT_FALSE(fs::exists(dir / "results.h5.tmp"));

  h5::File f = h5::File::open(w.h5_path());
  EXPECT_EQ(f.attribute_int("snapshot_count"), 2);
  EXPECT_EQ(f.read_doubles("snapshots/time"), (std::vector<double>{0.0, 0.25}));
  EXPECT_EQ(f.attribute_double("time", "snapshots/000001"), 0.25);
  // Snapshot 0 has unchanged geometry.
  EXPECT_EQ(f.read_doubles("snapshots/000000/vertices"), f.read_doubles("mesh/vertices"));
  const auto v = f.read_doubles("snapshots/000001/vertices");
  std::size_t i = 0;
  for (const Vec3& p : m.blocks[0].vertices()) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[3 * i + static_cast<std::size_t>(c)], p[c] + (c == 2 ? 1.0 : 0.0), kTol);
    ++i;
  }
  for (const Vec3& p : m.blocks[1].vertices()) {
    // Rz(90): (dx, dy) -> (-dy, dx) about the centroid.
    const Vec3 d = p - Vec3(1.5, 0.5, 0.5);
    const Vec3 e = Vec3(1.5, 0.5, 0.5) + Vec3(-d.y(), d.x(), d.z());
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[3 * i + static_cast<std::size_t>(c)], e[c], kTol);
    ++i;
  }
  const auto speed = f.read_doubles("snapshots/000001/face/speed");
  const auto fb = f.read_ints("mesh/face_block");
  ASSERT_EQ(speed.size(), 12u);
  for (std::size_t k = 0; k < 12; ++k) EXPECT_EQ(speed[k], fb[k] == 0 ? 2.0 : 3.0);
  EXPECT_EQ(f.dims("snapshots/000001/face/velocity"), (h5::Dims{12, 3}));
  EXPECT_EQ(f.read_doubles("snapshots/000001/block/speed"), (std::vector<double>{2.0, 3.0}));
  EXPECT_EQ(f.attribute_string("unit", "snapshots/000001/block/velocity"), "m/s");
  // With centroids given, the displacement c - c0 of every block is added: block 0 rose 1 m, block 1 turned
  // in place; snapshot 0 (no centroids) has none.
  EXPECT_EQ(f.read_doubles("snapshots/000001/block/displacement"), (std::vector<double>{0, 0, 1, 0, 0, 0}));
  EXPECT_EQ(f.attribute_string("unit", "snapshots/000001/face/displacement"), "m");
  EXPECT_FALSE(f.exists("snapshots/000000/block/displacement"));
  f.close();

  // XDMF: a temporal collection of the two snapshots; all references resolve.
  const std::string xml = slurp(w.xdmf_path());
  EXPECT_NE(xml.find(R"(CollectionType="Temporal")"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Time Value="0"/>)"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Time Value="0.25"/>)"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Attribute Name="velocity" AttributeType="Vector" Center="Cell">)"), std::string::npos);
  // 2 snapshot grids x (topology + geometry + 6 static attributes) + 3 fields in the second (speed,
  // velocity, displacement) + fractures 5.
  EXPECT_EQ(check_xdmf_against_h5(dir), 2u * 8u + 3u + 5u);
  fs::remove_all(dir);
}

TEST(Results, BadSnapshotIsRejectedAndLeavesFilesUntouched) {
  const fs::path dir = fresh_dir("badsnap");
  ResultsWriter w(dir, two_boxes(), "two_boxes");
  w.add_snapshot(1.0, {}, {}, {});
  const std::string before = slurp(w.xdmf_path());
  EXPECT_THROW(w.add_snapshot(2.0, std::vector<double>{1, 2}, {}, {}), std::invalid_argument);  // 2 values for 2 blocks
  EXPECT_THROW(w.add_snapshot(2.0, {}, std::vector<double>{2, 0, 0, 0, 1, 0, 0, 0}, {}),
               std::invalid_argument);  // |q| = 2
  EXPECT_THROW(w.add_snapshot(2.0, {}, {}, {{"bad name", "", 1, {1, 2}}}), std::invalid_argument);
  EXPECT_THROW(w.add_snapshot(2.0, {}, {}, {{"x", "", 1, {1, 2, 3}}}), std::invalid_argument);
  EXPECT_THROW(w.add_snapshot(2.0, {}, {}, {{"x", "", 2, {1, 2, 3, 4}}}), std::invalid_argument);
  EXPECT_EQ(w.snapshot_count(), 1u);
  EXPECT_EQ(slurp(w.xdmf_path()), before);
  EXPECT_EQ(h5::File::open(w.h5_path()).attribute_int("snapshot_count"), 1);
  fs::remove_all(dir);
}

TEST(Results, DiscFractureOutlineIsARegularPolygonOfItsRadius) {
  const fs::path dir = fresh_dir("disc");
  blocks::Model m;
  m.blocks.push_back(blocks::Polyhedron::box(Vec3(0, 0, 0), Vec3(4, 4, 4)));
  blocks::Fracture d;
  d.id = 0;
  d.shape = blocks::FractureShape::Disc;
  d.center = Vec3(2, 2, 2);
  d.radius = 1.5;
  d.plane.normal = Vec3(0, std::sin(0.3), std::cos(0.3));
  d.plane.offset = d.plane.normal.dot(d.center);
  m.fractures.push_back(d);
  ResultsWriter w(dir, m, "disc");
  h5::File f = h5::File::open(w.h5_path());
  const auto ov = f.read_doubles("fractures/outline/vertices");
  ASSERT_EQ(ov.size() % 3, 0u);
  ASSERT_GE(ov.size() / 3, 24u);
  for (std::size_t i = 0; i < ov.size() / 3; ++i) {
    const Vec3 p(ov[3 * i], ov[3 * i + 1], ov[3 * i + 2]);
    EXPECT_NEAR((p - d.center).norm(), 1.5, kTol);       // on the circle
    EXPECT_NEAR(d.plane.signed_distance(p), 0.0, kTol);  // in the plane
  }
  fs::remove_all(dir);
}
