#include "engine/law_pass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/simd/dispatch.hpp"
#include "engine/contact_detection.hpp"
#include "engine/contact_kernel.hpp"
#include "engine/detection_schedule.hpp"
#include "joints/contact_damping.hpp"

namespace talus::engine {

namespace {

constexpr std::size_t kHistoryAhead = 16;  // prefetch distance of the history records [slots]

/// A new sub-contact first detected across a gap (interaction range > 0) was never in contact [overlap m,
/// radii r_a + r_b m]: it is not bonded and carries no in-situ stress.
inline bool born_across_gap(double overlap, double radii) { return overlap < -1e-12 * radii; }

}  // namespace

/// The arrays of one pass, hoisted so that the compiler sees plain pointers, and its constants.
struct LawPass::Frame {
  const World* world;
  std::size_t live, storage, pair_total;  // sub-contacts in the list; slots, holes included; pairs
  double dt, h, zeta, tolerance_factor;   // this step and the last one [s]; zeta; normal_margin_tolerance
  bool advance_all, initial_stress, book_geometry;
  const Mat3* stress;  // the in-situ stress (initial_stress)
  const BodyId *A, *B;
  Vec3* point;
  const Vec3* normal;
  const double* area;
  double* overlap;
  joints::ContactHistory* history;
  Vec3* force;
  double *normal_force, *elastic, *drift;
  std::uint8_t *events, *exceeded;
  const double* margin;
  const std::uint8_t *keep, *fresh;
  const Vec3* normal_old;
  const double *area_old, *elastic_old;
  const int* law_of;
  const double* effective_mass;
  const joints::JointLaw* laws;
  const std::uint8_t *uses_area, *vector_law;
  const std::size_t* pair_begin;
  const std::uint32_t* pair_count;
  const std::uint8_t* rule;
  const std::array<std::size_t, 2>* chunk_start;
  const double* spin_reach;
  double* resultant;
  double stamp;
  // The vector kernel (null: none this pass), its width, and whether the run form steps whole face-face pairs.
  detail::KeptCoulombKernel kernel;
  int width;
  bool run_form;
  detail::KeptContactArgs args;
  joints::LinearCoulombLaws coulomb;
};

/// Per position in a chunk (sub-contact order): the energies, summed in that order at the end; and the pending
/// batch of the vector kernel, filled across pairs.
struct LawPass::Chunk {
  std::array<double, kEnergyChunk> elastic, slip, viscous, geometry;
  std::size_t lane_slot[8], lane_at[8];
  int lanes = 0;
};

LawPass::LawPass(double contact_damping, std::optional<Mat3> initial_stress, double tolerance)
    : zeta_(contact_damping), tolerance_(tolerance), initial_stress_(initial_stress) {}

void LawPass::restore(const State& s) {
  first_evaluation_ = s.first_evaluation;
  last_dt_ = s.last_dt;
  elastic_ = s.elastic;
  friction_ = s.friction;
  viscous_ = s.viscous;
  geometry_ = s.geometry;
  approach_valid_ = false;
}

LawPass::Frame LawPass::frame(const World& world, SubContactStore& store, const ContactLaws& laws, double dt,
                              bool advance_all) {
  SubContactArrays& c = store.slots();
  Frame f{};
  f.world = &world;
  f.live = store.live();
  f.storage = c.history.size();
  f.pair_total = store.pair_total();
  f.dt = dt, f.h = last_dt_, f.zeta = zeta_, f.tolerance_factor = tolerance_;
  f.advance_all = advance_all;
  f.initial_stress = first_evaluation_ && initial_stress_.has_value();
  f.stress = initial_stress_ ? &*initial_stress_ : nullptr;
  // The first pass sets the initial elastic energy (World's ledger); later ones book what a detection changed.
  f.book_geometry = !first_evaluation_;
  f.A = c.a.data(), f.B = c.b.data(), f.point = c.point.data(), f.normal = c.normal.data(), f.area = c.area.data();
  f.overlap = c.overlap.data(), f.history = c.history.data(), f.force = c.force.data();
  f.normal_force = c.normal_force.data(), f.elastic = c.elastic.data(), f.drift = c.drift.data();
  f.events = c.events.data(), f.margin = c.normal_margin.data();
  // The re-detection test of every sub-contact, evaluated here on the drift just advanced and read by the next
  // detection schedule (nothing changes the drift, margin or overlap in between).
  if (store.exceeded().size() < f.storage) store.exceeded().resize(f.storage);
  f.exceeded = store.exceeded().data();
  f.keep = store.keep().data(), f.fresh = store.fresh().data(), f.normal_old = store.normal_old().data();
  // Slots index the storage (holes included), not the list: every detection sizes these to it; a model restored
  // from a checkpoint has them empty until its first detection.
  if (store.area_old().size() < f.storage)
    store.area_old().resize(f.storage, 0.0), store.elastic_old().resize(f.storage, 0.0);
  f.area_old = store.area_old().data(), f.elastic_old = store.elastic_old().data();
  f.law_of = store.law_of().data(), f.effective_mass = store.effective_mass().data();
  f.laws = laws.laws().data(), f.uses_area = laws.uses_area(), f.vector_law = laws.vector_kernel();
  f.pair_begin = store.pair_begins(), f.pair_count = store.pair_counts(), f.rule = store.pair_rules();
  f.chunk_start = store.chunk_starts();
  // The vector kernel steps kept sub-contacts of a law with a vector form eight or four at a time, bitwise as
  // the scalar path (engine/contact_kernel.hpp); it has no dashpot and no in-situ stress. The run form (4 lanes,
  // AVX2) steps each whole face-face pair, also beside the 8-lane kernel unless 8 lanes only were asked for:
  // its contiguous loads and in-register resultant beat the 8-lane kernel's gathers (docs/engine.md, "Vector
  // kernels"). Bitwise alike: each width is bitwise the scalar path.
  const int simd_lanes = world.simd_lanes();
  f.kernel = f.zeta == 0.0 && !f.initial_stress ? detail::kept_coulomb_kernel(simd_lanes, f.width) : nullptr;
  f.run_form = f.kernel != nullptr && simd::runs(simd_lanes, 4);
  f.coulomb = laws.coulomb();
  if (f.kernel && f.live > 0)
    f.args = {f.A,
              f.B,
              world.position(0).data(),
              world.velocity(0).data(),
              world.angular_velocity(0).data(),
              world.radius_data(),
              f.point->data(),
              f.normal->data(),
              f.area,
              f.overlap,
              f.drift,
              reinterpret_cast<double*>(f.history),
              f.force->data(),
              f.normal_force,
              f.elastic,
              f.events,
              f.law_of,
              f.h,
              f.margin,
              f.exceeded,
              f.tolerance_factor};
  // A record of an earlier pass (or of another pair, after a new pair list) never has this pass's stamp.
  f.stamp = ++resultant_stamp_;
  if (pair_resultant_.size() < detail::kResultantDoubles * (f.storage / 4 + 1))
    pair_resultant_.resize(detail::kResultantDoubles * (f.storage / 4 + 1), std::numeric_limits<double>::quiet_NaN());
  f.resultant = pair_resultant_.data();
  if (!approach_valid_) index_approach(world, store);
  // |w| r of every block [m/s] (the approach rule's bound of a support point's turn), once per block.
  spin_reach_.resize(static_cast<std::size_t>(world.body_count()));
  for (BodyId i = 0; i < world.body_count(); ++i)
    spin_reach_[static_cast<std::size_t>(i)] = world.angular_velocity(i).norm() * world.radius(i);
  f.spin_reach = spin_reach_.data();
  return f;
}

void LawPass::index_approach(const World& world, const SubContactStore& store) {
  const BodyId* A = store.slots().a.data();
  const BodyId* B = store.slots().b.data();
  approach_.clear();
  for (std::size_t k = 0; k < store.pair_total(); ++k) {
    if (store.pair_rule(k) != kPairApproach || store.pair_count(k) == 0) continue;
    const std::size_t first = store.pair_begin(k);
    const Vec3& nk = store.slots().normal[first];
    approach_.push_back({{nk.x(), nk.y(), nk.z()},
                         tolerance_ * (world.radius(A[first]) + world.radius(B[first])),
                         first,
                         store.pair_count(k),
                         A[first],
                         B[first]});
  }
  approach_valid_ = true;
}

void LawPass::run(const World& world, SubContactStore& store, const ContactLaws& laws, double dt, bool advance_all) {
  const Frame f = frame(world, store, laws, dt, advance_all);
  const std::size_t chunks = (f.live + kEnergyChunk - 1) / kEnergyChunk;
  chunk_sums_.resize(chunks);
  std::uint64_t vector_lanes = 0;
#pragma omp parallel for schedule(static) reduction(+ : vector_lanes) if (chunks > 1 && static_cast<std::ptrdiff_t>(f.live) >= kParallelMin)
  for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(chunks); ++c)
    step_chunk(f, static_cast<std::size_t>(c), vector_lanes);
  step_approach_pairs(f);
  vector_lanes_ += vector_lanes;
  store.set_tested(true);
  const bool book_geometry = f.book_geometry;
  first_evaluation_ = false;
  sum_energies(store.take_dropped_energy(), book_geometry);
  last_dt_ = dt;
}

void LawPass::sum_energies(double dropped, bool book_geometry) {
  double elastic_total = 0.0, slip_total = 0.0, viscous_total = 0.0;
  double geometry_total = dropped;
  for (const std::array<double, 4>& cs : chunk_sums_) {
    elastic_total += cs[0];
    slip_total += cs[1];
    viscous_total += cs[2];
    geometry_total += cs[3];
  }
  elastic_ = elastic_total;
  friction_ += slip_total;
  viscous_ += viscous_total;
  if (book_geometry) geometry_ += geometry_total;
}

void LawPass::step_chunk(const Frame& f, std::size_t c, std::uint64_t& vector_lanes) {
  Chunk chunk;
  // The history record kHistoryAhead slots on; of a sub-contact that slipped in the last step (and will likely
  // slip again) also its second cache line, where a slip adds to the plastic shear.
  const auto prefetch_history = [&](std::size_t s) {
    if (s + kHistoryAhead >= f.storage) return;
    __builtin_prefetch(f.history + s + kHistoryAhead, 1);
    if (f.events[s + kHistoryAhead] & joints::kSlipping)
      __builtin_prefetch(&f.history[s + kHistoryAhead].plastic_shear, 1);
  };
  const auto add_lane = [&](std::size_t s, std::size_t q) {
    prefetch_history(s);
    chunk.lane_slot[chunk.lanes] = s, chunk.lane_at[chunk.lanes] = q;
    if (++chunk.lanes == f.width) {
      step_batch(f, chunk, chunk.lane_slot, chunk.lane_at, chunk.lanes, vector_lanes);
      chunk.lanes = 0;
    }
  };
  const bool vector_kernel = f.kernel != nullptr;
  // The chunk's sub-contacts in key order: pair ranges from (pair, offset) chunk_start[c] on.
  std::size_t left = std::min(f.live, (c + 1) * kEnergyChunk) - c * kEnergyChunk;
  std::size_t pair = f.chunk_start[c][0], offset = f.chunk_start[c][1], q = 0;
  for (; left > 0; ++pair, offset = 0) {
    if (pair >= f.pair_total) break;
    const std::size_t first = f.pair_begin[pair], range_end = first + f.pair_count[pair];
    const std::size_t end = std::min(range_end, first + offset + left);
    // (keep[first] is read only for a pair with slots: an empty pair's `first` may be the end of the storage)
    const auto kept = [&] { return f.advance_all || f.keep[first] != 0; };
    if (f.rule[pair] == kPairVector && vector_kernel && kept()) {
      // Kept, every sub-contact with an area and a vector law: all go to the vector kernel; four slots of one pair
      // (a face-face pair) as a batch of the run form, which reads them without gathers (the pending batch waits;
      // the lanes are independent). Read as streams, its slots need no software prefetch.
      if (end - (first + offset) == 4 && f.run_form) {
        step_run(f, chunk, first + offset, q, offset == 0 && f.pair_count[pair] == 4, vector_lanes);
      } else {
        for (std::size_t s = first + offset, at = q; s < end; ++s, ++at) add_lane(s, at);
      }
      q += end - (first + offset);
      left -= end - (first + offset);
      continue;
    }
    if (f.rule[pair] == kPairApproach && kept()) {
      // Kept under the approach rule: stepped by step_approach_pairs. Its energies are +0, which the chunk sums
      // may skip without changing a bit (a sum from +0 never becomes -0).
      left -= end - (first + offset);
      continue;
    }
    double pair_drift = std::numeric_limits<double>::quiet_NaN();  // computed at its first inert sub-contact
    for (std::size_t s = first + offset; s < range_end && left > 0; ++s, --left, ++q) {
      if (is_inert(f.area[s], f.uses_area[f.law_of[s]])) {
        step_inert(f, chunk, s, q, pair_drift, f.rule[pair] == kPairApproach);
      } else if (vector_kernel && (f.advance_all || f.keep[s] != 0) && f.vector_law[f.law_of[s]]) {
        add_lane(s, q);
      } else {
        step_scalar(f, chunk, s, q);
      }
    }
  }
  if (chunk.lanes > 0) step_batch(f, chunk, chunk.lane_slot, chunk.lane_at, chunk.lanes, vector_lanes);
  double elastic_sum = 0.0, slip_sum = 0.0, viscous_sum = 0.0, geometry_sum = 0.0;
  for (std::size_t i = 0; i < q; ++i) {
    elastic_sum += chunk.elastic[i];
    slip_sum += chunk.slip[i];
    viscous_sum += chunk.viscous[i];
    geometry_sum += chunk.geometry[i];
  }
  chunk_sums_[c] = {elastic_sum, slip_sum, viscous_sum, geometry_sum};
}

void LawPass::step_scalar(const Frame& f, Chunk& chunk, std::size_t s, std::size_t q) {
  const World& world = *f.world;
  const double h = f.h;
  // Rigid-motion update of the kept geometry (overlap change = relative normal velocity x the last step, point
  // moved with the mean motion, at the point before the move), then the law at the moved point.
  const BodyId a = f.A[s], b = f.B[s];
  const Vec3 xa = world.position(a), xb = world.position(b);
  const Vec3 ua = world.velocity(a), ub = world.velocity(b);
  const Vec3 wa = world.angular_velocity(a), wb = world.angular_velocity(b);
  const double radii = world.radius(a) + world.radius(b);
  // Relative velocity of any point x of either block in the frame of the other: v_rel(p) + (w_b - w_a) x (x - p),
  // with |x - p| <= 2 (r_a + r_b).
  const double spin_drift = (wb - wa).norm() * 2.0 * radii;
  const Vec3 n = f.normal[s];
  // A sub-contact that follows the rigid motion has no new normal and is not new.
  const bool advanced = f.advance_all || f.keep[s] != 0;
  const bool fresh = !advanced && f.fresh[s] != 0;
  Vec3 p = f.point[s];
  if (advanced) {
    const Vec3 va = ua + wa.cross(p - xa), vb = ub + wb.cross(p - xb);
    f.overlap[s] -= (vb - va).dot(n) * h;
    f.drift[s] += ((vb - va).norm() + spin_drift) * h;
    p += 0.5 * (va + vb) * h;
    f.point[s] = p;
  }
  f.exceeded[s] = margin_exceeded(f.drift[s], f.margin[s], f.tolerance_factor * radii) ? 1 : 0;
  const Vec3 v_rel = Vec3(ub + wb.cross(p - xb)) - Vec3(ua + wa.cross(p - xa));
  joints::ContactKinematics k;
  k.normal = n;
  k.normal_old = advanced ? n : f.normal_old[s];
  k.twist = fresh ? 0.0 : 0.5 * h * n.dot(wa + wb);
  k.overlap = f.overlap[s];
  k.shear_increment = fresh ? Vec3::Zero() : Vec3(v_rel * h);
  k.area = f.area[s];
  k.dt = f.dt;
  k.closing_velocity = -v_rel.dot(n);
  k.effective_mass = f.effective_mass[s];
  const joints::JointLaw& law = f.laws[f.law_of[s]];
  // A sub-contact first detected across a gap (interaction range > 0) was never in contact: it is not bonded (no
  // peak tensile strength or cohesion, no intact bridge) and carries no in-situ stress.
  const bool gap = (fresh || f.initial_stress) && born_across_gap(k.overlap, radii);
  if (fresh && gap) joints::mark_never_bonded(f.history[s]);
  if (f.initial_stress && !gap) {
    const joints::JointStress js = joints::joint_stress_from_tensor(*f.stress, n);
    joints::set_initial_stress(law, k, js.sigma_n, js.tau, f.history[s]);
  }
  const joints::ContactResult r = joints::evaluate(law, k, f.history[s]);
  Vec3 force = r.normal_force * n + r.shear_force;
  double dissipated = r.damping_dissipation;
  if (f.zeta > 0.0 && r.normal_force > 0.0) {
    // No shear dashpot on a slipping contact: its shear force is the Coulomb limit, and a dashpot would add a
    // rate-dependent resistance to sliding. Nor on a new one: its first step has no shear increment, so the law
    // cannot tell whether it slips, and a dashpot on the whole tangential velocity brakes a block that lands
    // sliding in one step (a frictionless cube spinning at 0.05 rad/s on a pedestal turned 0.435 rad instead of
    // 0.8 in 16 s, and the dashpot's dissipation estimate c v^2 dt, wrong for a force that large, broke the
    // energy balance: test_verification.cpp, EnergyLedger).
    const joints::DashpotForce d =
        joints::contact_dashpot(joints::stiffness(law, k, f.history[s]), k.effective_mass, f.zeta, n, v_rel,
                                k.closing_velocity, !fresh && !(r.events & joints::kSlipping), f.dt);
    force += d.force;
    dissipated += d.dissipated;
  }
  f.force[s] = force;
  f.normal_force[s] = r.normal_force;
  f.elastic[s] = r.elastic_energy;
  f.events[s] = r.events;
  chunk.elastic[q] = r.elastic_energy;
  chunk.slip[q] = r.slip_dissipation;
  chunk.viscous[q] = dissipated;
  // A detected sub-contact's springs hold the stresses of the law on the new area: the change of area (all of it
  // for a new sub-contact) changed their energy without work. The sphere laws' stiffness does not depend on the
  // area.
  double geometry = 0.0;
  if (!advanced && f.book_geometry) {
    const double a_old = f.area_old[s];
    if (a_old == 0.0) geometry = r.elastic_energy;
    else if (f.uses_area[static_cast<std::size_t>(f.law_of[s])])
      // energy per area at the mean of the old and the new state (trapezoid rule: second order in dt; a
      // sub-contact of area 0 is inert)
      geometry = (k.area - a_old) * 0.5 * (r.elastic_energy / k.area + f.elastic_old[s] / a_old);
  }
  chunk.geometry[q] = geometry;
}

void LawPass::step_inert(const Frame& f, Chunk& chunk, std::size_t s, std::size_t q, double& pair_drift,
                         bool by_approach) {
  // A sub-contact without area (a polygon of coplanar faces that degenerated to a segment or a point,
  // docs/joints.md) carries nothing whatever its overlap: no law, force 0, its history kept as it is, its geometry
  // as detected until the pair is re-detected. Only its drift advances, so that the margin rule re-detects the
  // pair once it could have an area again; the bound is any point's, so one value per pair (`pair_drift`,
  // computed at its first such sub-contact of the chunk) serves all of them.
  const World& world = *f.world;
  const bool advanced = f.advance_all || f.keep[s] != 0;
  const BodyId a = f.A[s], b = f.B[s];
  const double tolerance = f.tolerance_factor * (world.radius(a) + world.radius(b));
  if (advanced) {
    if (std::isnan(pair_drift)) {
      const Vec3 xa = world.position(a), xb = world.position(b);
      const Vec3 wa = world.angular_velocity(a), wb = world.angular_velocity(b);
      const Vec3 va = world.velocity(a) + wa.cross(f.point[s] - xa), vb = world.velocity(b) + wb.cross(f.point[s] - xb);
      pair_drift = ((vb - va).norm() + (wb - wa).norm() * 2.0 * (world.radius(a) + world.radius(b))) * f.h;
    }
    f.drift[s] += pair_drift;
  } else {
    if (f.fresh[s] != 0 && born_across_gap(f.overlap[s], world.radius(a) + world.radius(b)))
      joints::mark_never_bonded(f.history[s]);
    // Written once, at the evaluation after the detection; kept, the slot holds these zeros (the merge and the
    // compaction copy them, a checkpoint restores them).
    f.force[s] = Vec3::Zero();
    f.normal_force[s] = 0.0;
    f.elastic[s] = 0.0;
    f.events[s] = 0;
  }
  f.exceeded[s] = (by_approach ? approach_exceeded(f.overlap[s], f.drift[s], tolerance)
                               : margin_exceeded(f.drift[s], f.margin[s], tolerance))
      ? 1
      : 0;
  chunk.elastic[q] = chunk.slip[q] = chunk.viscous[q] = 0.0;
  chunk.geometry[q] = !advanced && f.book_geometry && f.area_old[s] != 0.0 ? -f.elastic_old[s] : 0.0;
}

void LawPass::finish_lanes(const Frame& f, Chunk& chunk, const std::size_t* slots, const std::size_t* at, int count,
                           unsigned done, const double* slip, std::uint64_t& vector_lanes) {
  // The energies of `count` sub-contacts the kernel stepped (`done`: its mask); the others by the scalar path.
  vector_lanes += static_cast<std::uint64_t>(__builtin_popcount(done));
  for (int l = 0; l < count; ++l) {
    if (done >> l & 1u) {
      chunk.elastic[at[l]] = f.elastic[slots[l]];
      chunk.slip[at[l]] = slip[l];
      chunk.viscous[at[l]] = 0.0;
      chunk.geometry[at[l]] = 0.0;
    } else {
      step_scalar(f, chunk, slots[l], at[l]);
    }
  }
}

void LawPass::step_batch(const Frame& f, Chunk& chunk, const std::size_t* slots, const std::size_t* at, int count,
                         std::uint64_t& vector_lanes) {
  double slip[8];
  const unsigned done = f.kernel(f.args, f.coulomb, slots, count, slip);
  finish_lanes(f, chunk, slots, at, count, done, slip, vector_lanes);
}

void LawPass::step_run(const Frame& f, Chunk& chunk, std::size_t first, std::size_t q, bool whole_pair,
                       std::uint64_t& vector_lanes) {
  // If these are all the pair's slots (not the end of a pair split between chunks), the kernel also sums its
  // resultant.
  std::size_t slots[4], at[4];
  for (int l = 0; l < 4; ++l) slots[l] = first + static_cast<std::size_t>(l), at[l] = q + static_cast<std::size_t>(l);
  double slip[4];
  double* pair_sum = whole_pair ? f.resultant + detail::kResultantDoubles * (first / 4) : nullptr;
  const unsigned done = detail::kept_coulomb_run_avx2(f.args, f.coulomb, first, slip, pair_sum, f.stamp);
  finish_lanes(f, chunk, slots, at, 4, done, slip, vector_lanes);
}

void LawPass::step_approach_pairs(const Frame& f) const {
  // The kept pairs of the approach rule: inert, so only their drift advances, a bound of how much deeper they get
  // along their normal n from the motion of the centroids and the turn of each block about its own: (n.(v_a -
  // v_b) + |w_a| r_a + |w_b| r_b) h. A loop of their own over their compact records: their slots are stored after
  // the others (the split layout), and the loop reads nothing else of them.
  const World& world = *f.world;
  const ApproachPair* approach = approach_.data();
  const std::ptrdiff_t approach_count = static_cast<std::ptrdiff_t>(approach_.size());
#pragma omp parallel for schedule(static) if (approach_count >= kParallelMin)
  for (std::ptrdiff_t j = 0; j < approach_count; ++j) {
    const ApproachPair& p = approach[j];
    if (!f.advance_all && f.keep[p.first] == 0) continue;  // detected this step: stepped by the chunk loop
    const Vec3 n(p.normal[0], p.normal[1], p.normal[2]);
    const double pair_drift =
        (n.dot(world.velocity(p.a) - world.velocity(p.b)) + f.spin_reach[p.a] + f.spin_reach[p.b]) * f.h;
    for (std::size_t s = p.first; s < p.first + p.count; ++s) {
      f.drift[s] += pair_drift;
      f.exceeded[s] = approach_exceeded(f.overlap[s], f.drift[s], p.tolerance) ? 1 : 0;
    }
  }
}

}  // namespace talus::engine
