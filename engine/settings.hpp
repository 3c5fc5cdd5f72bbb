#pragma once
/// Mechanics run control and explicit blocks ([rock], [mechanics], [[block]]). Owned by engine/;
/// read by io/read_mechanics.cpp. Plain data: the World and the run driver validate what they use.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "blocks/domain_surfaces.hpp"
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
  /// Faces chosen by name: every block face on this face of the intact volume (a cut model only); unset =
  /// chosen by the plane below.
  std::optional<blocks::DomainSurface> surface;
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

/// What a face of the intact volume does to the blocks that have a face on it ([boundary_conditions]).
enum class FaceRule : std::int8_t {
  Free = 0,    ///< nothing: a free surface
  Fixed = 1,   ///< the blocks on it are fixed (the rock continues beyond it)
  Roller = 2,  ///< the blocks on it keep that face in its plane: no motion along its normal (frictionless)
  Loaded = 3,  ///< free, loaded by the [[boundary]] entries that name it (`surface`)
};
const char* face_rule_name(FaceRule r);

/// Fix or free chosen blocks ([[boundary_conditions.blocks]]), after the face rules, in the order given.
struct BlockRuleSettings {
  std::vector<int> ids;            ///< block indices (cut model order, or [[block]] order)
  std::optional<Vec3> region_min;  ///< with region_max: every block whose centroid lies in the box [m]
  std::optional<Vec3> region_max;
  bool fixed = true;  ///< fix them, or free them (also of a face rule)
  std::string key;    ///< "boundary_conditions.blocks[0]", for messages
};

/// Boundary conditions of a cut model's blocks: one rule per face of the intact volume and block rules.
struct BoundaryConditionSettings {
  /// Per blocks::DomainSurface. Defaults: base fixed; west, east, south, north rollers; the rest free.
  std::array<FaceRule, blocks::kDomainSurfaceCount> rule = [] {
    std::array<FaceRule, blocks::kDomainSurfaceCount> r{};
    r.fill(FaceRule::Free);
    r[static_cast<int>(blocks::DomainSurface::Base)] = FaceRule::Fixed;
    for (blocks::DomainSurface s : {blocks::DomainSurface::West, blocks::DomainSurface::East,
                                    blocks::DomainSurface::South, blocks::DomainSurface::North})
      r[static_cast<int>(s)] = FaceRule::Roller;
    return r;
  }();
  /// Per surface: true when the case set the rule (a warning then says "set in the case", else "default").
  std::array<bool, blocks::kDomainSurfaceCount> given{};
  std::vector<BlockRuleSettings> blocks;
};

/// How a relaxation starts (docs/engine.md, "Quasi-static answers near the limit").
enum class Initialisation : std::int8_t {
  None = 0,          ///< gravity and loads at full value from the first step, joints at their strength
  ElasticFirst = 1,  ///< joints with unlimited shear strength until equilibrium, then their strength
  GravityRamp = 2,   ///< gravity, applied forces and boundary loads ramped up linearly over `ramp_steps`
};
const char* initialisation_name(Initialisation i);

/// Time-step control of a dynamic run by added mass (docs/engine.md, "Mass scaling").
enum class MassScaling : std::int8_t {
  None = 0,
  /// The step is chosen so that the mass added to the blocks below it (each made denser until its own
  /// critical step reaches it) is at most `mass_scaling_limit` of the free blocks' mass.
  AddedMass = 1,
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
  /// Face rules and block rules of a cut model ([boundary_conditions]).
  BoundaryConditionSettings boundary_conditions;
  /// How the run starts; unset = ElasticFirst for a relaxation, None for a dynamic run.
  std::optional<Initialisation> initialisation;
  /// GravityRamp: steps over which the loads rise linearly from 0 to their value.
  std::int64_t ramp_steps = 2000;
  /// ElasticFirst: step limit of the elastic phase (the run goes on with the joints' strength after it).
  std::int64_t elastic_max_steps = 50000;
  MassScaling mass_scaling = MassScaling::None;
  /// AddedMass: largest mass that may be added, as a fraction of the free blocks' real mass [-].
  double mass_scaling_limit = 0.01;
  /// A free block moving more than this fraction of its bounding radius in one step is a numerical
  /// failure (World::set_step_motion_limit) [-].
  double step_motion_limit = 0.25;
  /// A sub-contact deeper than this fraction of the smaller block's bounding radius is a numerical failure
  /// (one block has passed into the other); at the start it is only a warning [-].
  double penetration_limit = 0.5;
  /// A pair overlapping at the start by more than this fraction of the smaller block's bounding radius is
  /// reported (RunReport::initial_overlaps) [-].
  double initial_overlap_limit = 0.01;
  /// Explicit blocks ([[block]]); used when no cut model exists.
  std::vector<BlockSettings> blocks;
};

}  // namespace talus::engine
