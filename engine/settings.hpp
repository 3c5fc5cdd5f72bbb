#pragma once
/// Mechanics run control and explicit blocks ([rock], [mechanics], [[block]]). Owned by engine/;
/// read by io/read_mechanics.cpp. Plain data: the World and the run driver validate what they use.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace talus::engine {

struct RockSettings {
  double density = 2600.0;  ///< [kg/m^3]
};

/// How the run ends: relaxation to equilibrium, or a dynamic run of a given duration.
enum class RunMode : std::int8_t { Relax = 0, Dynamic = 1 };

/// Non-physical damping applied to the body motion (contact viscous damping is separate).
enum class DampingKind : std::int8_t {
  None = 0,   ///< undamped (dynamics; contact damping may still act)
  Local = 1,  ///< Cundall local damping: F_d = -alpha |F| sign(v), per component
  /// Combined damping (Cundall 1987): F_d = -alpha |F| (sign(v) - sign(F)) / 2 per component (0 at v = 0),
  /// i.e. alpha F while the force decelerates the motion, so a steady or freely accelerating motion is not
  /// damped.
  Combined = 2,
};

/// An explicit block of the case file ([[block]]), so that small scenes need no cutting.
enum class BlockShape : std::int8_t { Box = 0, Prism = 1, Polyhedron = 2 };

struct BlockSettings {
  std::string name;  ///< optional label (defaults to "block<i>")
  BlockShape shape = BlockShape::Box;
  Vec3 size = Vec3::Ones();  ///< box edge lengths [m] (Box)
  /// Prism: base polygon (convex, z ignored) extruded by `height` along z; Polyhedron: points whose
  /// convex hull is the block [m], in the block's own frame (moved so that the centroid is at `position`).
  std::vector<Vec3> vertices;
  double height = 1.0;                   ///< prism height [m]
  Vec3 position = Vec3::Zero();          ///< centroid [m]
  Vec3 rotation = Vec3::Zero();          ///< rotation about x, then y, then z (fixed axes) [deg]
  bool fixed = false;                    ///< fixed blocks move only with their prescribed velocity
  double density = 0.0;                  ///< [kg/m^3]; 0 = use [rock]
  Vec3 velocity = Vec3::Zero();          ///< initial velocity; for fixed blocks the prescribed velocity [m/s]
  Vec3 angular_velocity = Vec3::Zero();  ///< initial / prescribed angular velocity, world frame [deg/s]
  Vec3 force = Vec3::Zero();             ///< applied force at the centroid [N]
};

/// A load on the block faces of a boundary plane ([[boundary]]), as the boundary stress conditions of
/// 3DEC. Every face of a block (its world shape when the run starts) whose vertices all lie within
/// `tolerance` of the plane and whose outward normal is within 1 degree of `normal` is loaded.
enum class BoundaryLoadKind : std::int8_t {
  Traction = 0,  ///< fixed traction vector t [Pa] (its direction does not follow the face)
  Pressure = 1,  ///< normal pressure p [Pa], compressive positive: t = -p n, n the face's current normal
  Stress = 2,    ///< stress tensor sigma [Pa], tension positive: t = sigma n, n the face's current normal
};

struct BoundarySettings {
  Vec3 point = Vec3::Zero();    ///< a point of the plane [m]
  Vec3 normal = Vec3::UnitZ();  ///< outward normal of the loaded faces (unit after reading) [-]
  double tolerance = 1e-6;      ///< largest distance of a face vertex from the plane [m]
  BoundaryLoadKind kind = BoundaryLoadKind::Pressure;
  Vec3 traction = Vec3::Zero();  ///< [Pa] (Traction)
  double pressure = 0.0;         ///< [Pa] (Pressure)
  Mat3 stress = Mat3::Zero();    ///< [Pa] (Stress)
  /// Where the entry was given, for the error when the plane selects no face.
  std::string file;
  int line = 0;
  std::string key;  ///< dotted key, e.g. "boundary[0].plane"
};

struct MechanicsSettings {
  Vec3 gravity = Vec3(0, 0, -9.81);  ///< [m/s^2]
  RunMode mode = RunMode::Relax;
  /// Duration of a dynamic run [s] (mode = Dynamic).
  double time = 1.0;
  DampingKind damping = DampingKind::Local;
  /// Local damping coefficient alpha [-], in [0, 1). 0.8 is the usual choice for statics.
  double local_damping = 0.8;
  /// Viscous contact damping as a fraction of critical damping of each sub-contact spring [-], in [0, 1].
  double contact_damping = 0.0;
  /// Time step [s]; 0 = automatic (safety * critical estimate).
  double dt = 0.0;
  /// Fraction of the critical time step used when dt is automatic [-], in (0, 1].
  double dt_safety = 0.5;
  /// Density scaling (quasi-static only): inertial masses are raised so that every block's critical step
  /// is at least dt / dt_safety; gravity still uses the real mass.
  bool density_scaling = false;
  /// Step limit for either mode.
  std::int64_t max_steps = 200000;
  /// Relaxation stops when both unbalanced-force ratios are below these [-].
  double ratio_max = 1e-5;
  double ratio_mean = 1e-6;
  /// Steps between history records (time series CSV) and convergence checks.
  std::int64_t history_interval = 10;
  /// A block is "moving" in the summary when its speed exceeds this [m/s].
  double moving_velocity = 1e-4;
  /// Contact geometry is re-detected once some block has moved this far since the last detection;
  /// in between, contacts are advanced kinematically (engine/contacts.hpp) [m]. 0 = every step.
  double geometry_update_distance = 0.0;
  /// Relative motion of a kept pair that does not count against its normal margin, as a fraction of
  /// r_a + r_b [-] (engine::ContactModelSettings::normal_margin_tolerance).
  double normal_margin_tolerance = 1e-7;
  /// The SIMD setting of every vector kernel (World::set_simd_lanes, core/simd/dispatch.hpp): 0 = the widest
  /// width the CPU runs, 1 = the scalar path, 4 or 8 = only the kernels of that width. Results do not depend on it.
  int simd_lanes = 0;
  /// Steps between result snapshots (results.h5) of a cut model; 0 = first and last state only.
  std::int64_t snapshot_interval = 0;
  /// In-situ stress tensor [Pa], tension positive (compression < 0), symmetric; applied to every contact
  /// at the first step (engine::ContactModelSettings::initial_stress). Absent = contacts start unloaded.
  std::optional<Mat3> initial_stress;
  /// Boundary face loads ([[boundary]]); faces are selected when the run starts (engine::run).
  std::vector<BoundarySettings> boundaries;
  /// Explicit blocks ([[block]]); used when no cut model exists.
  std::vector<BlockSettings> blocks;
};

}  // namespace talus::engine
