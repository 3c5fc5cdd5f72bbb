#pragma once
/// results.h5 + results.xdmf: the blocks of a cut model for ParaView, and time series of per-block
/// fields added as snapshots while a simulation runs. Layout in docs/io.md.
///
///   io::ResultsWriter w(out_dir, model, kase.name);         // writes results.h5 and results.xdmf
///   w.add_snapshot(t, centroids, rotations, {{"velocity", "m/s", 3, v}});  // each call: atomic rewrite
///
/// Both files are replaced atomically (temporary file + rename), the .h5 before the .xdmf, so at any
/// moment the pair on disk is complete and consistent: an interrupted run keeps every snapshot it
/// finished.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "blocks/model.hpp"

namespace talus::io {

/// A per-block field of one snapshot.
struct BlockField {
  std::string name;            ///< dataset / ParaView array name, e.g. "velocity" ([A-Za-z0-9_]+)
  std::string unit;            ///< e.g. "m/s" (stored as attribute `unit`)
  int components = 1;          ///< 1 (scalar) or 3 (vector)
  std::vector<double> values;  ///< block-major: components values per block, blocks in model order
};

class ResultsWriter {
 public:
  /// Writes `<dir>/results.h5` and `<dir>/results.xdmf` for `model` (atomically) and keeps the reference
  /// geometry that snapshots move. `case_name` is stored as an attribute. Throws std::runtime_error if
  /// the files cannot be written.
  ResultsWriter(std::filesystem::path dir, const blocks::Model& model, const std::string& case_name);

  /// Adds snapshot number snapshot_count() at `time` [s]. `centroids`: current centroid of every block
  /// (3 per block) [m]; `rotations`: rotation of every block from its cut orientation as unit
  /// quaternions (w, x, y, z per block) [-]. The moved vertices are c + R (v - c0), c0 being the
  /// centroid in the cut model. Either span may be empty (= unchanged / identity). Rewrites results.h5
  /// and results.xdmf atomically. When `centroids` are given, the snapshot also holds the field
  /// "displacement" [m] = c - c0 of every block (unless `fields` has one). Throws std::invalid_argument for
  /// arrays of the wrong size or bad field names.
  void add_snapshot(double time, std::span<const double> centroids, std::span<const double> rotations,
                    const std::vector<BlockField>& fields);

  std::size_t snapshot_count() const { return times_.size(); }
  const std::filesystem::path& h5_path() const { return h5_; }
  const std::filesystem::path& xdmf_path() const { return xdmf_; }

 private:
  struct SnapshotInfo {
    std::vector<std::pair<std::string, int>> fields;  // name, components
  };
  void write_xdmf() const;

  std::filesystem::path h5_, xdmf_;
  std::size_t blocks_ = 0, faces_ = 0, vertices_ = 0, topology_size_ = 0, fractures_ = 0;
  std::size_t fracture_vertices_ = 0, fracture_topology_size_ = 0, fracture_outlines_ = 0;
  std::vector<double> ref_vertices_;   ///< 3 per vertex, cut model [m]
  std::vector<double> ref_centroids_;  ///< 3 per block [m]
  std::vector<int> vertex_block_;      ///< block of each vertex
  std::vector<int> face_block_;        ///< block of each face
  std::vector<double> times_;
  std::vector<SnapshotInfo> snapshots_;
};

/// Name of snapshot `k`'s group in results.h5: "/snapshots/000042".
std::string snapshot_group(std::size_t k);

}  // namespace talus::io
