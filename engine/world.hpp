#pragma once
/// The mechanical world: rigid convex polyhedral blocks and the explicit time step.
///
/// State lives in contiguous per-body arrays (structure of arrays) because every step touches all of it;
/// shapes and names are kept apart. The body frame of a block is its principal frame with the origin at
/// the centroid, so the inertia tensor is diagonal there and the orientation quaternion maps principal
/// axes to world axes.
///
/// Time integration (leapfrog = central difference; velocities at half steps):
///   v(n+1/2) = v(n-1/2) + dt (F(n) + F_damp(n)) / m              (first step: dt/2, so v(1/2) = v(dt/2))
///   x(n+1)   = x(n) + dt v(n+1/2)
///   L(n+1/2) = L(n-1/2) + dt (T(n) + T_damp(n))                    (world angular momentum)
///   q(n+1)   = free rotation of q(n) over dt at constant L(n+1/2)  (engine/rotation.hpp)
/// Forces on a block: gravity, applied force/torque, and contact forces from the Interactions object.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "blocks/polyhedron.hpp"
#include "core/simd/dispatch.hpp"
#include "core/timer.hpp"
#include "engine/body_state.hpp"
#include "core/types.hpp"
#include "engine/energy.hpp"
#include "engine/settings.hpp"

namespace talus::engine {

class World;
struct WorldState;

/// How a block enters the world.
struct BodyDefinition {
  blocks::Polyhedron shape;              ///< in world coordinates at t = 0 [m]
  double density = 2600.0;               ///< [kg/m^3]
  bool fixed = false;                    ///< moves only with its prescribed velocity
  Vec3 velocity = Vec3::Zero();          ///< initial (or prescribed, if fixed) velocity [m/s]
  Vec3 angular_velocity = Vec3::Zero();  ///< initial (or prescribed) angular velocity, world frame [rad/s]
  Vec3 applied_force = Vec3::Zero();     ///< constant force at the centroid [N]
  Vec3 applied_torque = Vec3::Zero();    ///< constant torque [N m]
  std::string name;                      ///< label for messages ("block<id>" if empty)
  /// Roller boundary: outward unit normals of faces held in their planes (the block moves only along
  /// them and turns only about their common normal; two distinct normals or more stop every rotation).
  std::vector<Vec3> roller_normals{};
};

/// A uniform load on one face of one block ([[boundary]], selected by engine::select_boundary_faces).
struct BoundaryFaceLoad {
  BodyId body = -1;
  int face = -1;  ///< index into local_shape(body).faces()
  BoundaryLoadKind kind = BoundaryLoadKind::Pressure;
  Vec3 traction = Vec3::Zero();  ///< [Pa] (Traction)
  double pressure = 0.0;         ///< [Pa], compressive positive (Pressure)
  Mat3 stress = Mat3::Zero();    ///< [Pa], tension positive (Stress)
};

/// Resultant of a uniform traction over a plane face: force, and torque about the block centroid.
struct FaceResultant {
  Vec3 force = Vec3::Zero();   ///< [N]
  Vec3 torque = Vec3::Zero();  ///< [N m]
};

/// Forces between blocks (contact detection + joint laws). World::step() calls compute() once per step,
/// after gravity and applied loads are set and before integration (which applies the damping). An implementation adds
/// its per-body resultants with World::add_contact_resultants() and keeps its own energy terms.
class Interactions {
 public:
  virtual ~Interactions() = default;
  /// Computes the contact forces of the current configuration; dt is the step about to be taken [s].
  virtual void compute(World& world, double dt) = 0;
  /// Elastic energy stored in the contact springs now [J].
  virtual double elastic_energy() const = 0;
  /// Cumulative frictional dissipation [J].
  virtual double friction_dissipation() const = 0;
  /// Cumulative viscous (contact damping) dissipation [J].
  virtual double viscous_dissipation() const = 0;
  /// Cumulative elastic energy put into the contact springs (negative: taken out) by changes of the
  /// contact geometry rather than by the work of the contact forces [J]: a sub-contact whose area changes
  /// at a detection (the stress of a joint law acts on the new area), one that appears already loaded,
  /// one that vanishes loaded. Penalty contact with area-weighted springs is not conservative in these
  /// events (the force has no term for the change of area); the ledger books them so that the balance
  /// error measures only the time integration (docs/engine.md, "Energy").
  virtual double geometry_energy() const { return 0.0; }
  /// Largest stiffness per unit area any contact can have [Pa/m] (critical time step estimate).
  virtual double stiffness_scale() const = 0;
};

/// Critical time step of one block and what limits it.
struct CriticalStep {
  double dt = 0.0;          ///< [s]
  BodyId body = -1;         ///< the block with the smallest critical step
  bool rotational = false;  ///< limited by rotation rather than translation
};

class World {
 public:
  explicit World(const Vec3& gravity = Vec3(0, 0, -9.81));
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Adds a block. Throws InputError if the shape has no volume or the density is not positive.
  BodyId add_body(const BodyDefinition& def);
  int body_count() const { return static_cast<int>(body_.position.size()); }

  // ---- per-body state (read) ----
  const Vec3& position(BodyId i) const { return body_.position[i]; }                  ///< centroid [m]
  const Quat& orientation(BodyId i) const { return body_.orientation[i]; }            ///< principal frame -> world
  const Vec3& velocity(BodyId i) const { return body_.velocity[i]; }                  ///< at the last half step [m/s]
  const Vec3& angular_velocity(BodyId i) const { return body_.omega[i]; }             ///< world frame [rad/s]
  const Vec3& angular_momentum(BodyId i) const { return body_.angular_momentum[i]; }  ///< world [kg m^2/s]
  Vec3 displacement(BodyId i) const { return body_.position[i] - body_.initial_position[i]; }  ///< [m]
  /// Rotation since t = 0 (world frame): R such that x_now - c_now = R (x_0 - c_0).
  Quat rotation_since_start(BodyId i) const { return body_.orientation[i] * body_.initial_orientation[i].conjugate(); }
  /// Angle of rotation_since_start [rad], in [0, pi].
  double rotation_angle(BodyId i) const;
  double mass(BodyId i) const { return mass_[i]; }  ///< real mass [kg]
  /// Inertial mass used in the equation of motion (differs from mass() only with density scaling) [kg].
  double inertial_mass(BodyId i) const { return body_.inv_mass[i] > 0 ? 1.0 / body_.inv_mass[i] : mass_[i]; }
  const Vec3& principal_inertia(BodyId i) const { return body_.inertia[i]; }  ///< [kg m^2] (inertial)
  Mat3 inertia_world(BodyId i) const;                                         ///< [kg m^2]
  bool fixed(BodyId i) const { return fixed_[i] != 0; }
  /// True if the block is held by a roller boundary (BodyDefinition::roller_normals).
  bool roller(BodyId i) const { return constraint_of_[i] >= 0; }
  /// Mass that gravity acts on [kg]: the real mass, times the added-mass factor of mass scaling.
  double gravity_mass(BodyId i) const { return body_.gravity_mass[i]; }
  /// Added-mass factor of mass scaling (1 = none) [-].
  double mass_scale(BodyId i) const { return body_.gravity_mass[i] / mass_[i]; }
  const std::string& name(BodyId i) const { return name_[i]; }
  /// Shape in the body (principal) frame [m].
  const blocks::Polyhedron& local_shape(BodyId i) const { return local_shape_[i]; }
  /// Shape in world coordinates now [m].
  blocks::Polyhedron world_shape(BodyId i) const;
  /// World coordinates of a point given in the body frame [m].
  Vec3 to_world(BodyId i, const Vec3& local) const { return body_.orientation[i] * local + body_.position[i]; }
  /// Velocity of the material point at world position p [m/s].
  Vec3 point_velocity(BodyId i, const Vec3& p) const {
    return body_.velocity[i] + body_.omega[i].cross(p - body_.position[i]);
  }
  /// Bounding radius: largest distance of a vertex from the centroid [m].
  double radius(BodyId i) const { return radius_[i]; }
  const double* radius_data() const { return radius_.data(); }  ///< radius() of every block, contiguous [m]
  /// Total force of the last step before damping (gravity + applied + contacts) [N].
  const Vec3& unbalanced_force(BodyId i) const { return body_.force[i]; }
  const Vec3& unbalanced_torque(BodyId i) const { return body_.torque[i]; }
  /// Sum of the magnitudes of the contact forces on the block in the last step [N].
  double contact_force_magnitude(BodyId i) const { return body_.contact_force_abs[i]; }

  // ---- loads and control ----
  void set_velocity(BodyId i, const Vec3& v);
  void set_angular_velocity(BodyId i, const Vec3& w);
  void set_applied_force(BodyId i, const Vec3& f) { body_.applied_force[i] = f; }
  void set_applied_torque(BodyId i, const Vec3& t) { body_.applied_torque[i] = t; }
  const Vec3& gravity() const { return gravity_; }
  void set_gravity(const Vec3& g) { gravity_ = g; }
  /// Damping kind (local or combined, both with coefficient alpha in [0, 1)); kind None disables it.
  void set_damping(DampingKind kind, double alpha);
  DampingKind damping_kind() const { return damping_; }
  double damping_coefficient() const { return alpha_; }
  /// The SIMD setting of every vector kernel of the step (core/simd/dispatch.hpp): 0 = each at the widest width
  /// the CPU runs (the default), 1 = the scalar path only, 4 or 8 = only the kernels of that width. It governs
  /// the integrator's free-block kernel (engine/free_body_kernel.hpp) and, through the interactions, the narrow
  /// phase and the law pass. The results do not depend on it. Throws InputError for any other value.
  void set_simd_lanes(int lanes);
  int simd_lanes() const { return simd_lanes_; }
  /// Free-block steps done by that kernel since construction (the others by the scalar path).
  std::uint64_t integrate_vector_lanes() const { return integrate_vector_lanes_; }
  /// Boundary face loads, applied every step (replacing any earlier set). Throws InputError on a body or
  /// face index out of range or a non-finite load.
  void set_boundary_loads(std::vector<BoundaryFaceLoad> loads);
  const std::vector<BoundaryFaceLoad>& boundary_loads() const { return boundary_loads_; }
  /// Exact resultant of `load` on its face in the current configuration: with S = A n the face's area
  /// vector (outward) and c its centroid, t A = traction |S|, -p S or sigma S; torque (c - x) x F.
  FaceResultant boundary_face_resultant(const BoundaryFaceLoad& load) const;
  /// Resultant of the boundary loads on block i in the last step [N], [N m].
  const Vec3& boundary_force(BodyId i) const { return boundary_force_[i]; }
  const Vec3& boundary_torque(BodyId i) const { return boundary_torque_[i]; }
  void set_interactions(std::unique_ptr<Interactions> interactions);
  Interactions* interactions() { return interactions_.get(); }
  const Interactions* interactions() const { return interactions_.get(); }

  // ---- called by Interactions::compute ----
  /// Adds a contact resultant (force at the centroid plus torque about it) and the magnitude of the
  /// force to block i. Not thread safe: call it from a deterministic serial or per-body loop.
  void add_contact_resultant(BodyId i, const Vec3& force, const Vec3& torque, double magnitude) {
    body_.contact_force[i] += force;
    body_.contact_torque[i] += torque;
    body_.contact_force_abs[i] += magnitude;
  }

  // ---- time stepping ----
  /// Critical time step estimate [s] for contact stiffness per area k [Pa/m] (see docs/engine.md):
  /// translation dt_t = sqrt(2 m / (k S)), rotation dt_r = sqrt(2 I_min / (k S R^2)), S the block's
  /// surface area, R its bounding radius; the minimum over the free blocks.
  CriticalStep critical_step(double stiffness_per_area) const;
  /// The critical step of block i alone for stiffness k: min(dt_t, dt_r) as above [s].
  double own_critical_step(BodyId i, double stiffness_per_area) const;
  /// Density scaling: raises each free block's inertial mass and moments so that its critical step for
  /// stiffness k is at least dt / safety. Gravity keeps using the real mass.
  void scale_density(double stiffness_per_area, double dt, double safety);
  /// Mass scaling of dynamics (added mass, as explicit FEM codes add it): every free block whose own
  /// critical step for stiffness k is below dt / safety gets its mass and moments multiplied by the factor
  /// that raises it to dt / safety, and gravity acts on the scaled mass (a block's motion under its own
  /// weight and friction does not depend on its density). Returns the added mass [kg].
  double add_mass_for_step(double stiffness_per_area, double dt, double safety);
  /// Factor on gravity, applied forces and boundary loads (a load ramp), in [0, 1] [-].
  void set_load_factor(double f) { load_factor_ = f; }
  double load_factor() const { return load_factor_; }
  /// A free block may move at most this fraction of its bounding radius in one step (translation plus
  /// rotation times the radius); beyond it World::step throws NumericalError naming it (0 = no check).
  void set_step_motion_limit(double fraction) { step_motion_limit_ = fraction; }
  /// Advances one step of dt seconds. Throws NumericalError (naming the block and a smaller step) on
  /// NaN/Inf or on energy growth that the loads cannot explain.
  void step(double dt);
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  const EnergyLedger& energy() const { return energy_; }
  /// Wall seconds per stage: "contacts" (the sum of its five contacts.* stages), "integrate" (with the damping).
  StageTimes& stage_times() { return stage_times_; }
  const StageTimes& stage_times() const { return stage_times_; }

  /// Unbalanced-force ratios (docs/engine.md): with f_i = (|m_i g + F_applied,i| + sum_c |F_c,i|) / 2 the
  /// force magnitude acting on free block i and fbar the mean of f_i over the free blocks,
  /// ratio_max = max_i |F_unbalanced,i| / fbar, ratio_mean = mean_i |F_unbalanced,i| / fbar.
  struct UnbalancedRatios {
    double max = 0.0, mean = 0.0;
    BodyId worst = -1;
  };
  UnbalancedRatios unbalanced_ratios() const;

  /// Hash of the complete dynamic state (bitwise), to compare runs (thread-count independence).
  std::uint64_t state_hash() const;

 private:
  void start_ledger();
  void integrate(double dt);
  void check_stability(double dt) const;
  void check_step_motion(double dt) const;
  void compute_boundary_loads();
  struct BoundaryFaceGeometry {
    Vec3 area;      // outward area vector of the face, body frame [m^2]
    Vec3 centroid;  // area centroid relative to the block centroid, body frame [m]
  };
  BoundaryFaceGeometry boundary_face_geometry(const BoundaryFaceLoad& load) const;
  FaceResultant boundary_face_resultant(const BoundaryFaceLoad& load, const BoundaryFaceGeometry& g) const;

  // per-body state a run changes (restored by a checkpoint)
  BodyState body_;
  // per-body data rebuilt from the case or recomputed every step
  std::vector<std::uint8_t> fixed_;
  std::vector<double> mass_;
  std::vector<Vec3> boundary_force_, boundary_torque_;  // resultants of boundary_loads_, this step
  std::vector<blocks::Polyhedron> local_shape_;
  std::vector<double> radius_, surface_area_;
  std::vector<std::string> name_;
  // Roller boundaries: per body an index into constraints_ (-1 = none).
  struct RollerConstraint {
    Mat3 translation = Mat3::Identity();  // projector onto the allowed translations
    Vec3 axis = Vec3::Zero();             // the one allowed rotation axis (unit), or zero: no rotation
  };
  std::vector<int> constraint_of_;
  std::vector<RollerConstraint> constraints_;
  /// integrate() of a roller block: the forces projected on the allowed motions (the roller's reaction
  /// takes the rest), the rotation about the one allowed axis integrated as a scalar. `sums` as integrate's
  /// per-chunk sums (kinetic, gravity, applied, damping, contact work).
  void step_roller(BodyId i, const RollerConstraint& c, const Vec3& f_grav, const Vec3& f_load, const Vec3& t_load,
                   double h, double dt, std::array<double, 5>& sums);

  Vec3 gravity_;
  double load_factor_ = 1.0;
  double step_motion_limit_ = 0.25;
  DampingKind damping_ = DampingKind::None;
  double alpha_ = 0.0;
  int simd_lanes_ = simd::kWidest;
  std::uint64_t integrate_vector_lanes_ = 0;
  std::vector<BoundaryFaceLoad> boundary_loads_;         // [[boundary]] face loads (state for checkpoints)
  std::vector<BoundaryFaceGeometry> boundary_geometry_;  // one per boundary_loads_ entry (derived)
  std::unique_ptr<Interactions> interactions_;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  EnergyLedger energy_;
  double local_dissipation_ = 0.0;  // cumulative work removed by local damping [J]
  double energy_floor_ = 0.0;       // energy below which growth is not judged [J]
  StageTimes stage_times_;

 public:
  // ---- checkpoint / restart (docs/reliability.md) ----
  /// The state a checkpoint must hold to continue this world bit for bit (see WorldState).
  WorldState export_state() const;
  /// Restores a state exported from a world built from the same case (same bodies in the same order).
  /// Throws InputError if the array sizes do not match body_count().
  void import_state(const WorldState& state);
  /// Hash of what the case builds and a run never changes (real masses, shapes in the body frame, initial
  /// pose, fixed flags): a restart checks it to refuse a checkpoint of a different model.
  std::uint64_t geometry_hash() const;
};

/// Everything of a World a checkpoint restores: the per-body arrays (BodyState: a new per-body field is declared
/// there once) and the scalar run state. Shapes, names, real masses, surface areas, radii and the fixed flags are
/// rebuilt from the case (checked by World::geometry_hash). A new scalar of the run state must be added here, in
/// export_state/import_state and in io/checkpoint.cpp.
struct WorldState {
  BodyState bodies;
  Vec3 gravity = Vec3::Zero();  ///< [m/s^2]
  DampingKind damping = DampingKind::None;
  double alpha = 0.0;  ///< local damping coefficient [-]
  double time = 0.0;   ///< [s]
  std::int64_t steps = 0;
  EnergyLedger energy;
  double local_dissipation = 0.0;                ///< [J]
  double energy_floor = 0.0;                     ///< [J]
  std::vector<BoundaryFaceLoad> boundary_loads;  ///< [[boundary]] loads on their selected faces
};

}  // namespace talus::engine
