#include "engine/contact_gather.hpp"

#include "engine/contact_kernel_args.hpp"

namespace talus::engine {

void ContactGather::index(const World& world, const std::vector<contact::BodyPair>& pairs) {
  const int n = world.body_count();
  body_begin_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const contact::BodyPair& p : pairs) {
    ++body_begin_[static_cast<std::size_t>(p.a) + 1];
    ++body_begin_[static_cast<std::size_t>(p.b) + 1];
  }
  for (int i = 0; i < n; ++i) body_begin_[static_cast<std::size_t>(i) + 1] += body_begin_[static_cast<std::size_t>(i)];
  body_pairs_.resize(2 * pairs.size());
  std::vector<int> fill(body_begin_.begin(), body_begin_.end() - 1);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    body_pairs_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pairs[k].a)]++)] = static_cast<int>(k);
    body_pairs_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pairs[k].b)]++)] = static_cast<int>(k);
  }
}

void ContactGather::classify(const World& world, const SubContactStore& store, const ContactLaws& laws,
                             const std::vector<contact::BodyPair>& pairs) {
  pair_active_.resize(store.pair_total());
  for (std::size_t k = 0; k < store.pair_total(); ++k) pair_active_[k] = carries_force(store, laws, k) ? 1 : 0;
  active_pairs_.resize(body_pairs_.size());
  body_active_.resize(static_cast<std::size_t>(world.body_count()));
  for (BodyId i = 0; i < world.body_count(); ++i) list(i, pairs);
}

void ContactGather::classify(const SubContactStore& store, const ContactLaws& laws,
                             const std::vector<contact::BodyPair>& pairs, std::size_t k) {
  const std::uint8_t active = carries_force(store, laws, k) ? 1 : 0;
  if (active == pair_active_[k]) return;
  pair_active_[k] = active;
  list(pairs[k].a, pairs);
  list(pairs[k].b, pairs);
}

bool ContactGather::carries_force(const SubContactStore& store, const ContactLaws& laws, std::size_t k) const {
  if (store.pair_rule(k) == kPairApproach || store.pair_count(k) == 0) return false;
  if (store.pair_rule(k) == kPairVector) return true;  // a kPairVector pair has an area
  // A pair whose sub-contacts are all inert (area 0: a degenerate polygon of coplanar faces, see LawPass) has
  // force 0 at every point: its points and forces are not read.
  const std::size_t begin = store.pair_begin(k);
  for (std::size_t s = begin; s < begin + store.pair_count(k); ++s)
    if (!laws.inert(store.slots().area[s], store.law_of()[s])) return true;
  return false;
}

void ContactGather::list(BodyId i, const std::vector<contact::BodyPair>& pairs) {
  const std::size_t u = static_cast<std::size_t>(i);
  int n = 0;
  for (int q = body_begin_[u]; q < body_begin_[u + 1]; ++q) {
    const std::size_t k = static_cast<std::size_t>(body_pairs_[static_cast<std::size_t>(q)]);
    if (pair_active_[k] != 0)
      active_pairs_[static_cast<std::size_t>(body_begin_[u] + n++)] =
          2 * static_cast<int>(k) + (pairs[k].b == i ? 1 : 0);
  }
  body_active_[u] = n;
}

void ContactGather::gather(World& world, const SubContactStore& store, const double* resultant, double stamp) const {
  const int n = world.body_count();
  const Vec3* point = store.slots().point.data();
  const Vec3* force = store.slots().force.data();
  const int* begin = body_begin_.data();
  const int* active = active_pairs_.data();
  const int* active_count = body_active_.data();
  const std::size_t* pair_begin = store.pair_begins();
  const std::uint32_t* pair_count = store.pair_counts();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (BodyId i = 0; i < n; ++i) {
    const Vec3 x = world.position(i);
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    double magnitude = 0.0;
    for (int q = begin[i]; q < begin[i] + active_count[i]; ++q) {
      const std::size_t k = static_cast<std::size_t>(active[q] >> 1);
      const bool side_b = (active[q] & 1) != 0;
      // The pair's resultant: the force sum, the torque sum about this block's centroid of each force at its
      // point, and the sum of the magnitudes, each over the pair's slots in slot order from the first slot's
      // term. The law kernel wrote it for the pairs it stepped as a run (stamped with this pass), with the same
      // operations in the same order (engine/contact_kernel_lanes.hpp); the other pairs are summed here.
      Vec3 fk, tk;
      double mk;
      const double* r = resultant + detail::kResultantDoubles * (pair_begin[k] / 4);
      if (pair_count[k] == 4 && r[detail::kResultantStamp] == stamp) {
        const double* torque = r + (side_b ? detail::kResultantTorqueB : detail::kResultantTorqueA);
        fk = Vec3(r[0], r[1], r[2]);
        mk = r[detail::kResultantMagnitude];
        tk = Vec3(torque[0], torque[1], torque[2]);
      } else {
        const std::size_t first = pair_begin[k], end = first + pair_count[k];
        // Eigen's cross and norm do the kernel's operations in its order (core/simd/vec3.hpp).
        fk = force[first];
        tk = (point[first] - x).cross(force[first]);
        mk = force[first].norm();
        for (std::size_t s = first + 1; s < end; ++s) {
          fk += force[s];
          tk += (point[s] - x).cross(force[s]);
          mk += force[s].norm();
        }
      }
      // b receives +F, a receives -F. The sign is a factor, not a branch; x * -1 is -x exactly, so f + (-1 F) is
      // f - F bit for bit.
      const double sign = side_b ? 1.0 : -1.0;
      f += sign * fk;
      t += sign * tk;
      magnitude += mk;
    }
    world.add_contact_resultant(i, f, t, magnitude);
  }
}

}  // namespace talus::engine
