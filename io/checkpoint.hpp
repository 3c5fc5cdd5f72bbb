#pragma once
/// Checkpoint files: the complete state of a mechanics run, written atomically to HDF5 so that
/// `talus run --restart FILE` continues the run bit for bit. Layout in docs/io.md, what is saved and why
/// in docs/reliability.md.
///
///   io::write_checkpoint(out / "checkpoint.h5", cp);     // in-memory image + one atomic write
///   io::Checkpoint cp = io::read_checkpoint(path);       // InputError naming the file if unreadable
///   io::check_checkpoint_matches(cp, path, case_json, seed, world);  // refuses another case / model
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "engine/world.hpp"

namespace talus::io {

/// Format name and version of the file (root attributes `format`, `format_version`).
inline constexpr const char* kCheckpointFormat = "talus-checkpoint";
inline constexpr std::int64_t kCheckpointFormatVersion = 5;

/// One results.h5 snapshot as the mechanics stage wrote it, kept so that a restart can write the same
/// snapshots again before continuing (results.h5 of a restarted run equals that of an uninterrupted one).
struct SnapshotRecord {
  double time = 0.0;              ///< [s]
  std::vector<double> centroids;  ///< 3 per block [m]
  std::vector<double> rotations;  ///< w, x, y, z per block [-]
  std::vector<double> velocity;   ///< 3 per block [m/s]
};

struct Checkpoint {
  std::string talus_version;    ///< Talus version that wrote the file
  std::string case_json;        ///< the resolved case (after --set) as JSON text
  std::uint64_t case_hash = 0;  ///< FNV-1a of case_json
  std::uint64_t seed = 0;       ///< case seed (the cutter is rebuilt from it)
  std::int64_t body_count = 0;
  std::uint64_t geometry_hash = 0;  ///< World::geometry_hash of the model the run started from
  engine::WorldState world;
  engine::ContactModelState contacts;
  engine::RunReport run;            ///< steps, time, dt, critical step and history so far
  std::int64_t next_snapshot = -1;  ///< step of the next results.h5 snapshot (-1: none)
  std::vector<SnapshotRecord> snapshots;
  /// A stress study of the coupled flow stage (app/stage_coupling.cpp): its finished states as JSON text, the
  /// world above being the state at the end of the last of them; empty for a mechanics run.
  std::string study_json;
};

/// FNV-1a 64-bit hash of a text.
std::uint64_t text_hash(const std::string& text);

/// Writes `cp` to `path` atomically (temporary file + rename). Throws std::runtime_error on failure.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& cp);

/// Reads a checkpoint. Throws InputError(file = path) if the file is missing, not HDF5, truncated, not a
/// Talus checkpoint, of another format version or Talus version, or lacks a dataset.
Checkpoint read_checkpoint(const std::filesystem::path& path);

/// Refuses (InputError naming `path`) a checkpoint written for another case (hash of the resolved case;
/// the message names the first differing key), another seed, or another block model (body count and
/// geometry hash of `world`, freshly built from the case).
void check_checkpoint_matches(const Checkpoint& cp, const std::filesystem::path& path, const std::string& case_json,
                              std::uint64_t seed, const engine::World& world);

}  // namespace talus::io
