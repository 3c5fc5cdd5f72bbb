#include "engine/world.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/error.hpp"
#include "engine/free_body_kernel.hpp"
#include "engine/rotation.hpp"

namespace talus::engine {

namespace {

/// Bodies per chunk of the deterministic sums: every energy sum is taken per chunk in body order and the
/// chunk sums are added in chunk order, so the result does not depend on the number of threads.
constexpr int kChunk = 128;

// The free-body kernel reads the per-body vectors as 3 doubles each and the orientations as 4 (x, y, z, w).
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Quat) == 4 * sizeof(double));

double surface_area(const blocks::Polyhedron& p) {
  double area = 0.0;
  for (const blocks::Face& f : p.faces()) {
    Vec3 s = Vec3::Zero();
    const Vec3& a = p.vertices()[f.loop[0]];
    for (std::size_t k = 1; k + 1 < f.loop.size(); ++k)
      s += (p.vertices()[f.loop[k]] - a).cross(p.vertices()[f.loop[k + 1]] - a);
    area += 0.5 * s.norm();
  }
  return area;
}

double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

/// Adds the work of one translational kick over h at the mean velocity vbar to a chunk's sums (index 1 gravity,
/// 2 applied and boundary loads, 3 damping, 4 contacts) [J].
void book_translation(std::array<double, 5>& s, const Vec3& f_grav, const Vec3& f_load, const Vec3& fd,
                      const Vec3& contact, const Vec3& vbar, double h) {
  s[1] += f_grav.dot(vbar) * h;
  s[2] += f_load.dot(vbar) * h;
  s[3] += fd.dot(vbar) * h;
  s[4] += contact.dot(vbar) * h;
}

/// Body damping force (or torque) for the total force f and the half-step velocity v, per world component:
/// local -alpha |F| sign(v); combined -alpha |F| (sign v - sign F) / 2 = alpha F while F opposes v, else 0.
Vec3 damping_of(const Vec3& f, const Vec3& v, double alpha, bool combined) {
  Vec3 d = Vec3::Zero();
  if (!(alpha > 0)) return d;
  for (int k = 0; k < 3; ++k)
    d[k] = combined ? (f[k] * v[k] < 0 ? alpha * f[k] : 0.0) : -alpha * std::abs(f[k]) * sign(v[k]);
  return d;
}

}  // namespace

World::World(const Vec3& gravity) : gravity_(gravity) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

BodyId World::add_body(const BodyDefinition& def) {
  const BodyId id = body_count();
  const std::string label = def.name.empty() ? "block" + std::to_string(id) : def.name;
  if (!(def.density > 0) || !std::isfinite(def.density))
    throw InputError(label + ": density must be positive and finite, got " + std::to_string(def.density));
  const blocks::MassProperties mp = def.shape.mass_properties();
  if (!(mp.volume > 0) || !std::isfinite(mp.volume))
    throw InputError(label + ": the block has no volume (degenerate or inside-out shape)");
  if (!(mp.principal_moments.minCoeff() > 0))
    throw InputError(label + ": the block has a zero principal moment of inertia (flat shape)");
  const Mat3& axes = mp.principal_axes;  // columns: principal axes in world coordinates, right-handed
  const Quat q0(axes);

  body_.position.push_back(mp.centroid);
  body_.orientation.push_back(q0.normalized());
  body_.initial_position.push_back(mp.centroid);
  body_.initial_orientation.push_back(q0.normalized());
  local_shape_.push_back(def.shape.transformed(axes.transpose(), -(axes.transpose() * mp.centroid)));
  double r = 0.0;
  for (const Vec3& v : local_shape_.back().vertices()) r = std::max(r, v.norm());
  radius_.push_back(r);
  surface_area_.push_back(surface_area(def.shape));
  name_.push_back(label);

  const double m = def.density * mp.volume;
  mass_.push_back(m);
  body_.inertia.push_back(def.density * mp.principal_moments);
  fixed_.push_back(def.fixed ? 1 : 0);
  body_.gravity_mass.push_back(m);
  body_.inv_mass.push_back(def.fixed ? 0.0 : 1.0 / m);
  constraint_of_.push_back(-1);
  if (!def.fixed && !def.roller_normals.empty()) {
    // Orthonormal basis of the held normals (Gram-Schmidt; near-parallel normals count once).
    std::vector<Vec3> basis;
    for (const Vec3& n : def.roller_normals) {
      if (!finite(n) || !(n.norm() > 0)) throw InputError(label + ": a roller normal must be a non-zero vector");
      Vec3 u = n.normalized();
      for (const Vec3& b : basis) u -= u.dot(b) * b;
      if (u.norm() > 1e-6) basis.push_back(u.normalized());
    }
    RollerConstraint c;
    for (const Vec3& b : basis) c.translation -= b * b.transpose();
    if (basis.size() == 1) c.axis = basis[0];
    constraint_of_.back() = static_cast<int>(constraints_.size());
    constraints_.push_back(c);
  }
  body_.applied_force.push_back(def.applied_force);
  body_.applied_torque.push_back(def.applied_torque);
  body_.prescribed_velocity.push_back(def.fixed ? def.velocity : Vec3::Zero());
  body_.prescribed_omega.push_back(def.fixed ? def.angular_velocity : Vec3::Zero());
  Vec3 v0 = def.velocity, w0 = def.angular_velocity;
  if (constraint_of_.back() >= 0) {
    const RollerConstraint& c = constraints_.back();
    v0 = c.translation * v0;
    w0 = w0.dot(c.axis) * c.axis;
  }
  body_.velocity.push_back(v0);
  const Mat3 inertia_world = axes * body_.inertia.back().asDiagonal() * axes.transpose();
  body_.angular_momentum.push_back(inertia_world * w0);
  body_.omega.push_back(w0);
  body_.force.push_back(Vec3::Zero());
  body_.torque.push_back(Vec3::Zero());
  body_.contact_force.push_back(Vec3::Zero());
  body_.contact_torque.push_back(Vec3::Zero());
  body_.contact_force_abs.push_back(0.0);
  boundary_force_.push_back(Vec3::Zero());
  boundary_torque_.push_back(Vec3::Zero());

  return id;
}

double World::rotation_angle(BodyId i) const {
  const Quat r = rotation_since_start(i);
  return 2.0 * std::atan2(r.vec().norm(), std::abs(r.w()));
}

Mat3 World::inertia_world(BodyId i) const {
  const Mat3 R = body_.orientation[i].toRotationMatrix();
  return R * body_.inertia[i].asDiagonal() * R.transpose();
}

blocks::Polyhedron World::world_shape(BodyId i) const {
  return local_shape_[i].transformed(body_.orientation[i].toRotationMatrix(), body_.position[i]);
}

void World::set_velocity(BodyId i, const Vec3& v) {
  if (fixed_[i]) body_.prescribed_velocity[i] = v;
  body_.velocity[i] = v;
}

void World::set_angular_velocity(BodyId i, const Vec3& w) {
  if (fixed_[i]) body_.prescribed_omega[i] = w;
  body_.angular_momentum[i] = inertia_world(i) * w;
  body_.omega[i] = w;
}

void World::set_damping(DampingKind kind, double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0)) throw InputError("local damping must be in [0, 1), got " + std::to_string(alpha));
  damping_ = kind;
  alpha_ = kind == DampingKind::None ? 0.0 : alpha;
}

void World::set_boundary_loads(std::vector<BoundaryFaceLoad> loads) {
  for (const BoundaryFaceLoad& l : loads) {
    if (l.body < 0 || l.body >= body_count())
      throw InputError("boundary load: body " + std::to_string(l.body) + " does not exist");
    if (l.face < 0 || l.face >= static_cast<int>(local_shape_[l.body].faces().size()))
      throw InputError("boundary load: block '" + name_[l.body] + "' has no face " + std::to_string(l.face));
    if (!finite(l.traction) || !std::isfinite(l.pressure) || !l.stress.allFinite())
      throw InputError("boundary load on block '" + name_[l.body] + "': the load must be finite [Pa]");
  }
  boundary_loads_ = std::move(loads);
  boundary_geometry_.clear();
  for (const BoundaryFaceLoad& l : boundary_loads_) boundary_geometry_.push_back(boundary_face_geometry(l));
  std::fill(boundary_force_.begin(), boundary_force_.end(), Vec3::Zero());
  std::fill(boundary_torque_.begin(), boundary_torque_.end(), Vec3::Zero());
}

World::BoundaryFaceGeometry World::boundary_face_geometry(const BoundaryFaceLoad& load) const {
  const blocks::Polyhedron& p = local_shape_[load.body];
  return {p.face_area(load.face) * p.faces()[static_cast<std::size_t>(load.face)].plane.normal,
          p.face_centroid(load.face)};
}

FaceResultant World::boundary_face_resultant(const BoundaryFaceLoad& load) const {
  return boundary_face_resultant(load, boundary_face_geometry(load));
}

FaceResultant World::boundary_face_resultant(const BoundaryFaceLoad& load, const BoundaryFaceGeometry& g) const {
  // The face's area vector and centroid are fixed in the body frame; a step only turns them with the block.
  const Mat3 R = body_.orientation[load.body].toRotationMatrix();
  const Vec3 arm = R * g.centroid;  // face centroid - block centroid [m]
  const Vec3 S = R * g.area;        // outward area vector [m^2]
  FaceResultant r;
  switch (load.kind) {
    case BoundaryLoadKind::Traction: r.force = load.traction * S.norm(); break;
    case BoundaryLoadKind::Pressure: r.force = -load.pressure * S; break;
    case BoundaryLoadKind::Stress: r.force = load.stress * S; break;
  }
  r.torque = arm.cross(r.force);
  return r;
}

void World::compute_boundary_loads() {
  if (boundary_loads_.empty()) return;
  std::fill(boundary_force_.begin(), boundary_force_.end(), Vec3::Zero());
  std::fill(boundary_torque_.begin(), boundary_torque_.end(), Vec3::Zero());
  for (std::size_t k = 0; k < boundary_loads_.size(); ++k) {  // serial, in load order: deterministic sums
    const BoundaryFaceLoad& l = boundary_loads_[k];
    if (fixed_[l.body]) continue;
    const FaceResultant r = boundary_face_resultant(l, boundary_geometry_[k]);
    boundary_force_[l.body] += load_factor_ == 1.0 ? r.force : Vec3(load_factor_ * r.force);
    boundary_torque_[l.body] += load_factor_ == 1.0 ? r.torque : Vec3(load_factor_ * r.torque);
  }
}

void World::set_interactions(std::unique_ptr<Interactions> interactions) { interactions_ = std::move(interactions); }

CriticalStep World::critical_step(double k) const {
  CriticalStep best;
  best.dt = std::numeric_limits<double>::infinity();
  if (!(k > 0)) return best;
  for (BodyId i = 0; i < body_count(); ++i) {
    if (fixed_[i]) continue;
    const double kt = k * surface_area_[i];
    const double kr = kt * radius_[i] * radius_[i];
    const double dt_t = std::sqrt(2.0 * inertial_mass(i) / kt);
    const double dt_r = std::sqrt(2.0 * body_.inertia[i].minCoeff() / kr);
    const double dt = std::min(dt_t, dt_r);
    if (dt < best.dt) best = {dt, i, dt_r < dt_t};
  }
  return best;
}

double World::own_critical_step(BodyId i, double k) const {
  const double kt = k * surface_area_[i];
  const double kr = kt * radius_[i] * radius_[i];
  return std::min(std::sqrt(2.0 * inertial_mass(i) / kt), std::sqrt(2.0 * body_.inertia[i].minCoeff() / kr));
}

void World::scale_density(double k, double dt, double safety) {
  if (!(k > 0) || !(dt > 0) || !(safety > 0)) return;
  const double target = dt / safety;
  for (BodyId i = 0; i < body_count(); ++i) {
    if (fixed_[i]) continue;
    const double kt = k * surface_area_[i];
    const double kr = kt * radius_[i] * radius_[i];
    const double dt_t = std::sqrt(2.0 * inertial_mass(i) / kt);
    const double dt_r = std::sqrt(2.0 * body_.inertia[i].minCoeff() / kr);
    if (dt_t < target) body_.inv_mass[i] /= (target / dt_t) * (target / dt_t);
    if (dt_r < target) {
      // Keep the world angular velocity: the angular momentum scales with the moments.
      const double s = (target / dt_r) * (target / dt_r);
      body_.inertia[i] *= s;
      body_.angular_momentum[i] *= s;
    }
  }
}

double World::add_mass_for_step(double k, double dt, double safety) {
  if (!(k > 0) || !(dt > 0) || !(safety > 0)) return 0.0;
  const double target = dt / safety;
  double added = 0.0;
  for (BodyId i = 0; i < body_count(); ++i) {
    if (fixed_[i]) continue;
    const double own = own_critical_step(i, k);
    if (!(own < target)) continue;
    // A denser block: mass, moments and weight by the same factor (both critical steps grow by its root).
    const double f = (target / own) * (target / own);
    added += (f - 1.0) * body_.gravity_mass[i];
    body_.inv_mass[i] /= f;
    body_.inertia[i] *= f;
    body_.angular_momentum[i] *= f;
    body_.gravity_mass[i] *= f;
  }
  return added;
}

void World::start_ledger() {
  double kinetic = 0.0, floor = 0.0;
  for (BodyId i = 0; i < body_count(); ++i) {
    if (fixed_[i]) continue;
    const double e =
        0.5 * body_.velocity[i].squaredNorm() * inertial_mass(i) + 0.5 * body_.omega[i].dot(body_.angular_momentum[i]);
    kinetic += e;
    // Growth below the energy of lifting every block by 1 nm (or 1e-9 of its kinetic energy) is
    // round-off territory and is not judged.
    floor += mass_[i] * std::max(gravity_.norm(), 1e-3) * 1e-9 + 1e-9 * e;
  }
  energy_.kinetic_initial = energy_.kinetic = kinetic;
  energy_floor_ = floor;
}

void World::step(double dt) {
  if (!(dt > 0) || !std::isfinite(dt))
    throw NumericalError("time step must be positive and finite, got " + std::to_string(dt));
  if (steps_ == 0) start_ledger();
  compute_boundary_loads();
  std::fill(body_.contact_force.begin(), body_.contact_force.end(), Vec3::Zero());
  std::fill(body_.contact_torque.begin(), body_.contact_torque.end(), Vec3::Zero());
  std::fill(body_.contact_force_abs.begin(), body_.contact_force_abs.end(), 0.0);
  if (interactions_) {
    Stopwatch sw;
    interactions_->compute(*this, dt);
    stage_times_.add("contacts", sw.seconds());
    if (steps_ == 0) energy_.elastic_initial = interactions_->elastic_energy();
  }
  integrate(dt);
  if (interactions_) {
    energy_.elastic = interactions_->elastic_energy();
    energy_.friction = interactions_->friction_dissipation();
    energy_.damping = local_dissipation_ + interactions_->viscous_dissipation();
    energy_.contact_geometry = interactions_->geometry_energy();
  }
  time_ += dt;
  ++steps_;
  check_stability(dt);
  check_step_motion(dt);
}

void World::check_step_motion(double dt) const {
  if (!(step_motion_limit_ > 0)) return;
  for (BodyId i = 0; i < body_count(); ++i) {
    if (fixed_[i]) continue;
    const double r = radius_[i];
    const double move = (body_.velocity[i].norm() + body_.omega[i].norm() * r) * dt;
    if (!(move > step_motion_limit_ * r)) continue;
    std::ostringstream msg;
    msg << "block '" << name_[i] << "' (id " << i << ") moved " << move << " m in one step at step " << steps_
        << " (t = " << time_ << " s, dt = " << dt << " s, speed " << body_.velocity[i].norm() << " m/s), more than "
        << step_motion_limit_ << " of its size (bounding radius " << r
        << " m): contacts cannot be resolved at this speed and it may pass through other blocks; check its "
           "initial velocity and the loads, or use a smaller time step";
    throw NumericalError(msg.str());
  }
}

void World::set_simd_lanes(int lanes) {
  simd::check_lanes(lanes);
  simd_lanes_ = lanes;
}

void World::integrate(double dt) {
  Stopwatch sw;
  const int n = body_count();
  const int chunks = (n + kChunk - 1) / kChunk;
  // Per chunk: kinetic, gravity work, applied work, damping work, contact work.
  std::vector<std::array<double, 5>> sums(static_cast<std::size_t>(chunks), {0, 0, 0, 0, 0});
  const double h = steps_ == 0 ? 0.5 * dt : dt;  // first kick is a half kick (velocities live at half steps)
  const double alpha = alpha_;
  const bool combined = damping_ == DampingKind::Combined;
  const Vec3 g = load_factor_ * gravity_;
  const bool ramped = load_factor_ != 1.0;  // applied loads scaled too: the scalar path only
  // Runs of `width` free blocks go through the vector kernel, bitwise the scalar path (engine/free_body_kernel.hpp);
  // the lanes it hands back, and the blocks after the last full run of a chunk, through the scalar path.
  int width = 0;
  const detail::FreeBodyKernel kernel = ramped ? nullptr : detail::free_body_kernel(simd_lanes_, width);
  detail::FreeBodyArgs args{};
  if (kernel && n > 0) {
    const detail::FreeBodyDamping damping = !(alpha > 0) ? detail::FreeBodyDamping::None
        : combined                                       ? detail::FreeBodyDamping::Combined
                                                         : detail::FreeBodyDamping::Local;
    args = {.fixed = fixed_.data(),
            .mass = body_.gravity_mass.data(),
            .inv_mass = body_.inv_mass.data(),
            .inertia = body_.inertia[0].data(),
            .applied_force = body_.applied_force[0].data(),
            .boundary_force = boundary_force_[0].data(),
            .applied_torque = body_.applied_torque[0].data(),
            .boundary_torque = boundary_torque_[0].data(),
            .contact_force = body_.contact_force[0].data(),
            .contact_torque = body_.contact_torque[0].data(),
            .position = body_.position[0].data(),
            .velocity = body_.velocity[0].data(),
            .angular_momentum = body_.angular_momentum[0].data(),
            .orientation = body_.orientation[0].coeffs().data(),
            .omega = body_.omega[0].data(),
            .force = body_.force[0].data(),
            .torque = body_.torque[0].data(),
            .gravity = {g.x(), g.y(), g.z()},
            .kick = h,
            .dt = dt,
            .alpha = alpha,
            .damping = damping};
  }
  std::uint64_t vector_lanes = 0;

#pragma omp parallel for schedule(static) reduction(+ : vector_lanes) if (chunks > 1)
  for (int c = 0; c < chunks; ++c) {
    std::array<double, 5> s{0, 0, 0, 0, 0};
    const auto step_body = [&](int i) {
      if (fixed_[i]) {
        body_.velocity[i] = body_.prescribed_velocity[i];
        body_.omega[i] = body_.prescribed_omega[i];
        // Power the moving boundary delivers to the blocks it touches.
        s[2] -= (body_.contact_force[i].dot(body_.velocity[i]) + body_.contact_torque[i].dot(body_.omega[i])) * dt;
        body_.force[i] = body_.contact_force[i];
        body_.torque[i] = body_.contact_torque[i];
        body_.position[i] += dt * body_.velocity[i];
        rotate_prescribed(body_.orientation[i], body_.omega[i], dt);
        return;
      }
      const Vec3 f_grav = body_.gravity_mass[i] * g;
      const Vec3 f_load =
          (ramped ? load_factor_ * body_.applied_force[i] : body_.applied_force[i]) + boundary_force_[i];
      const Vec3 t_load =
          (ramped ? load_factor_ * body_.applied_torque[i] : body_.applied_torque[i]) + boundary_torque_[i];
      if (constraint_of_[i] >= 0) {
        step_roller(i, constraints_[static_cast<std::size_t>(constraint_of_[i])], f_grav, f_load, t_load, h, dt, s);
        return;
      }
      const Vec3 f = f_grav + f_load + body_.contact_force[i];
      const Vec3 t = t_load + body_.contact_torque[i];
      body_.force[i] = f;
      body_.torque[i] = t;
      const Vec3 fd = damping_of(f, body_.velocity[i], alpha, combined),
                 td = damping_of(t, body_.omega[i], alpha, combined);
      // Translation.
      const Vec3 v_old = body_.velocity[i];
      body_.velocity[i] += (h * body_.inv_mass[i]) * (f + fd);
      const Vec3 vbar = 0.5 * (v_old + body_.velocity[i]);
      book_translation(s, f_grav, f_load, fd, body_.contact_force[i], vbar, h);
      body_.position[i] += dt * body_.velocity[i];
      // Rotation: kick the world angular momentum, then rotate freely at constant L.
      const Vec3 L_old = body_.angular_momentum[i];
      body_.angular_momentum[i] += h * (t + td);
      const Vec3 wbar =
          angular_velocity_of(body_.orientation[i], 0.5 * (L_old + body_.angular_momentum[i]), body_.inertia[i]);
      s[2] += t_load.dot(wbar) * h;
      s[3] += td.dot(wbar) * h;
      s[4] += body_.contact_torque[i].dot(wbar) * h;
      rotate_free_body(body_.orientation[i], body_.angular_momentum[i], body_.inertia[i], dt);
      body_.omega[i] = angular_velocity_of(body_.orientation[i], body_.angular_momentum[i], body_.inertia[i]);
      s[0] += 0.5 * body_.velocity[i].squaredNorm() / body_.inv_mass[i] +
          0.5 * body_.omega[i].dot(body_.angular_momentum[i]);
    };
    const int end = std::min(n, (c + 1) * kChunk);
    int i = c * kChunk;
    if (kernel)
      for (; i + width <= end; i += width) {
        // A batch with a roller block goes through the scalar path (the kernel has no constraints).
        if (!constraints_.empty() &&
            std::any_of(&constraint_of_[i], &constraint_of_[i] + width, [](int k) { return k >= 0; })) {
          for (int l = 0; l < width; ++l) step_body(i + l);
          continue;
        }
        alignas(64) double e[detail::kFreeBodyEnergies * detail::kFreeBodyMaxLanes];
        const unsigned done = kernel(args, i, e);
        vector_lanes += static_cast<std::uint64_t>(__builtin_popcount(done));
        for (int l = 0; l < width; ++l) {
          if (!(done >> l & 1u)) {
            step_body(i + l);
            continue;
          }
          // The scalar path's additions in its order (body order within the chunk).
          const auto at = [&](int row) { return e[row * width + l]; };
          s[1] += at(detail::kGravityWork);
          s[2] += at(detail::kAppliedForceWork);
          s[3] += at(detail::kDampingForceWork);
          s[4] += at(detail::kContactForceWork);
          s[2] += at(detail::kAppliedTorqueWork);
          s[3] += at(detail::kDampingTorqueWork);
          s[4] += at(detail::kContactTorqueWork);
          s[0] += at(detail::kKinetic);
        }
      }
    for (; i < end; ++i) step_body(i);
    sums[static_cast<std::size_t>(c)] = s;
  }
  integrate_vector_lanes_ += vector_lanes;
  std::array<double, 5> total{0, 0, 0, 0, 0};
  for (const auto& s : sums)
    for (int k = 0; k < 5; ++k) total[k] += s[k];
  energy_.kinetic = total[0];
  energy_.gravity += total[1];
  energy_.applied += total[2];
  local_dissipation_ -= total[3];
  energy_.damping = local_dissipation_;
  energy_.contact_work += total[4];
  stage_times_.add("integrate", sw.seconds());
}

void World::step_roller(BodyId i, const RollerConstraint& c, const Vec3& f_grav, const Vec3& f_load, const Vec3& t_load,
                        double h, double dt, std::array<double, 5>& s) {
  const bool combined = damping_ == DampingKind::Combined;
  const Vec3 f = c.translation * (f_grav + f_load + body_.contact_force[i]);
  body_.force[i] = f;
  const Vec3 fd = damping_of(f, body_.velocity[i], alpha_, combined);
  const Vec3 v_old = body_.velocity[i];
  body_.velocity[i] = c.translation * (v_old + (h * body_.inv_mass[i]) * (f + fd));
  const Vec3 vbar = 0.5 * (v_old + body_.velocity[i]);
  book_translation(s, f_grav, f_load, fd, body_.contact_force[i], vbar, h);
  body_.position[i] += dt * body_.velocity[i];
  // Rotation about the fixed axis a only: I_aa dw/dt = T . a, with I_aa = a^T I a, which a rotation about a
  // does not change.
  const Vec3& a = c.axis;
  const Vec3 t_all = t_load + body_.contact_torque[i];
  const Vec3 t = a.dot(t_all) * a;
  body_.torque[i] = t;
  if (a.isZero()) {
    body_.omega[i].setZero();
    body_.angular_momentum[i].setZero();
  } else {
    const double w_old = body_.omega[i].dot(a);
    const Vec3 td = damping_of(t, body_.omega[i], alpha_, combined);
    const double i_aa = a.dot(inertia_world(i) * a);
    const double w = w_old + h * (t + td).dot(a) / i_aa;
    const double wbar = 0.5 * (w_old + w);
    s[2] += t_load.dot(a) * wbar * h;
    s[3] += td.dot(a) * wbar * h;
    s[4] += body_.contact_torque[i].dot(a) * wbar * h;
    body_.omega[i] = w * a;
    rotate_prescribed(body_.orientation[i], body_.omega[i], dt);
    body_.angular_momentum[i] = inertia_world(i) * body_.omega[i];
  }
  s[0] +=
      0.5 * body_.velocity[i].squaredNorm() / body_.inv_mass[i] + 0.5 * body_.omega[i].dot(body_.angular_momentum[i]);
}

void World::check_stability(double dt) const {
  const double mechanical = energy_.kinetic + energy_.elastic;
  const bool not_finite = !std::isfinite(mechanical) || !std::isfinite(energy_.damping);
  // Physically kinetic + elastic <= energy put in (dissipation is never negative). An explicit scheme
  // beyond its stable step creates energy exponentially; twice the input is far beyond round-off and
  // the splitting error, and is reached within a few dozen steps of the onset.
  const bool growing = mechanical > 2.0 * std::max(energy_.input(), 0.0) + energy_floor_;
  if (!not_finite && !growing) return;
  // Name the block with the largest specific kinetic energy (or the first non-finite one).
  BodyId worst = -1;
  double worst_e = -1.0;
  for (BodyId i = 0; i < body_count(); ++i) {
    if (fixed_[i]) continue;
    if (!finite(body_.position[i]) || !finite(body_.velocity[i]) || !finite(body_.angular_momentum[i])) {
      worst = i;
      break;
    }
    const double e = body_.velocity[i].squaredNorm() + body_.omega[i].squaredNorm() * radius_[i] * radius_[i];
    if (e > worst_e) worst_e = e, worst = i;
  }
  double suggested = 0.5 * dt;
  if (interactions_) {
    const CriticalStep cs = critical_step(interactions_->stiffness_scale());
    if (std::isfinite(cs.dt)) suggested = std::min(suggested, 0.5 * cs.dt);
  }
  std::ostringstream msg;
  msg << "mechanics became unstable at step " << steps_ << " (t = " << time_ << " s, dt = " << dt
      << " s): " << (not_finite ? "non-finite state" : "kinetic + elastic energy grew beyond the work of the loads")
      << " (kinetic + elastic " << mechanical << " J, input " << energy_.input() << " J)";
  if (worst >= 0) msg << "; fastest block '" << name_[worst] << "' (id " << worst << ")";
  msg << "; suggested time step <= " << suggested << " s";
  throw NumericalError(msg.str());
}

World::UnbalancedRatios World::unbalanced_ratios() const {
  UnbalancedRatios r;
  double fsum = 0.0, usum = 0.0, umax = 0.0;
  int count = 0;
  for (BodyId i = 0; i < body_count(); ++i) {
    if (fixed_[i]) continue;
    fsum += 0.5 *
        ((body_.gravity_mass[i] * load_factor_ * gravity_ + load_factor_ * body_.applied_force[i] + boundary_force_[i])
             .norm() +
         body_.contact_force_abs[i]);
    const double u = body_.force[i].norm();
    usum += u;
    if (u > umax) umax = u, r.worst = i;
    ++count;
  }
  if (count == 0 || !(fsum > 0)) return r;
  const double fbar = fsum / count;
  r.max = umax / fbar;
  r.mean = usum / count / fbar;
  return r;
}

std::uint64_t World::state_hash() const {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  auto mix = [&h](const double* p, std::size_t count) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < count * sizeof(double); ++k) {
      h ^= bytes[k];
      h *= 1099511628211ULL;
    }
  };
  for (BodyId i = 0; i < body_count(); ++i) {
    mix(body_.position[i].data(), 3);
    mix(body_.velocity[i].data(), 3);
    mix(body_.angular_momentum[i].data(), 3);
    mix(body_.orientation[i].coeffs().data(), 4);
  }
  return h;
}

WorldState World::export_state() const {
  WorldState s;
  s.bodies = body_;
  s.gravity = gravity_;
  s.damping = damping_;
  s.alpha = alpha_;
  s.time = time_;
  s.steps = steps_;
  s.energy = energy_;
  s.local_dissipation = local_dissipation_;
  s.energy_floor = energy_floor_;
  s.boundary_loads = boundary_loads_;
  return s;
}

void World::import_state(const WorldState& s) {
  const std::size_t n = body_.position.size();
  for_each_field(s.bodies, [n](const char* what, const auto& array) {
    if (array.size() != n)
      throw InputError(std::string("state array '") + what + "' has " + std::to_string(array.size()) +
                       " entries, the world has " + std::to_string(n) + " blocks");
  });
  body_ = s.bodies;
  gravity_ = s.gravity;
  damping_ = s.damping;
  alpha_ = s.alpha;
  time_ = s.time;
  steps_ = s.steps;
  energy_ = s.energy;
  local_dissipation_ = s.local_dissipation;
  energy_floor_ = s.energy_floor;
  set_boundary_loads(s.boundary_loads);  // validated; their resultants are recomputed by the next step
}

std::uint64_t World::geometry_hash() const {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  auto mix = [&h](const void* p, std::size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < bytes; ++k) {
      h ^= b[k];
      h *= 1099511628211ULL;
    }
  };
  for (BodyId i = 0; i < body_count(); ++i) {
    mix(&mass_[i], sizeof(double));
    mix(&fixed_[i], 1);
    mix(body_.initial_position[i].data(), 3 * sizeof(double));
    mix(body_.initial_orientation[i].coeffs().data(), 4 * sizeof(double));
    for (const Vec3& v : local_shape_[i].vertices()) mix(v.data(), 3 * sizeof(double));
    if (constraint_of_[i] >= 0) {  // roller boundaries (a world without them hashes as before they existed)
      const RollerConstraint& c = constraints_[static_cast<std::size_t>(constraint_of_[i])];
      mix(c.translation.data(), 9 * sizeof(double));
      mix(c.axis.data(), 3 * sizeof(double));
    }
  }
  return h;
}

}  // namespace talus::engine
