#include "flow/system.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.hpp"

namespace talus::flow {

FlowSystem::FlowSystem(const Discretisation& d, std::vector<char> fixed, std::unique_ptr<LinearSolver> solver)
    : d_(d), fixed_(std::move(fixed)), solver_(std::move(solver)) {
  const std::size_t n = d.nodes();
  if (fixed_.size() != n) throw std::invalid_argument("FlowSystem: one fixed flag per node expected");
  dof_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (!fixed_[i]) {
      dof_[i] = int(free_.size());
      free_.push_back(int(i));
    }
  const int m = int(free_.size());
  // Pattern: diagonal of every unknown, off-diagonals of every free-free coupling.
  std::vector<Eigen::Triplet<double, int>> trip;
  trip.reserve(std::size_t(m) + 2 * d.couplings());
  for (int k = 0; k < m; ++k) trip.emplace_back(k, k, 0.0);
  for (std::size_t c = 0; c < d.couplings(); ++c) {
    const int i = dof_[d.ci[c]], j = dof_[d.cj[c]];
    if (i >= 0 && j >= 0 && i != j) trip.emplace_back(i, j, 0.0), trip.emplace_back(j, i, 0.0);
  }
  a_.resize(m, m);
  a_.setFromTriplets(trip.begin(), trip.end());
  a_.makeCompressed();
  auto slot = [&](int row, int col) {
    if (row < 0 || col < 0) return -1;
    const int* b = a_.innerIndexPtr() + a_.outerIndexPtr()[col];
    const int* e = a_.innerIndexPtr() + a_.outerIndexPtr()[col + 1];
    const int* p = std::lower_bound(b, e, row);
    return (p != e && *p == row) ? int(p - a_.innerIndexPtr()) : -1;
  };
  slot_.resize(d.couplings());
  for (std::size_t c = 0; c < d.couplings(); ++c) {
    const int i = dof_[d.ci[c]], j = dof_[d.cj[c]];
    slot_[c] = {slot(i, i), slot(j, j), i != j ? slot(i, j) : -1, i != j ? slot(j, i) : -1};
  }
  if (m > 0) solver_->analyse(a_);
}

void FlowSystem::check_connected() const {
  // Union-find of the nodes over conductive couplings; groups without a fixed node are floating.
  const std::size_t n = d_.nodes();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t c = 0; c < d_.couplings(); ++c)
    if (t_[d_.ce[c]] > 0) {
      const int a = find(d_.ci[c]), b = find(d_.cj[c]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<char> anchored(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (fixed_[i]) anchored[find(int(i))] = 1;
  int floating_nodes = 0;
  for (int i : free_)
    if (!anchored[find(i)]) ++floating_nodes;
  if (floating_nodes == 0) return;
  std::vector<int> ids;  // source fracture ids (network pieces when the discretisation does not say)
  for (std::size_t e = 0; e < d_.elements(); ++e) {
    const int node = d_.element_nodes[e * d_.nodes_per_element];
    const int f = d_.element_fracture[e];
    if (!anchored[find(node)]) ids.push_back(std::size_t(f) < d_.fracture_source.size() ? d_.fracture_source[f] : f);
  }
  // Nodes with no conductive element at all (every element zero transmissivity).
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::string list;
  for (std::size_t k = 0; k < ids.size() && k < 20; ++k) list += (k ? ", " : "") + std::to_string(ids[k]);
  if (ids.size() > 20) list += ", ... (" + std::to_string(ids.size()) + " in all)";
  throw NumericalError("the flow system is singular: " + std::to_string(floating_nodes) +
                       " head unknowns have no conductive path to a fixed-head face (fractures " +
                       (list.empty() ? std::string("none: zero transmissivity everywhere") : list) +
                       "); a cluster floats or its apertures are zero");
}

void FlowSystem::set_transmissivity(std::span<const double> t) {
  if (t.size() != d_.elements()) throw std::invalid_argument("FlowSystem: one transmissivity per element expected");
  for (double x : t)
    if (!(x >= 0) || !std::isfinite(x)) throw NumericalError("a transmissivity is negative, infinite or NaN");
  t_.assign(t.begin(), t.end());
  check_connected();
  double* v = a_.valuePtr();
  std::fill(v, v + a_.nonZeros(), 0.0);
  for (std::size_t c = 0; c < d_.couplings(); ++c) {
    const double w = t_[d_.ce[c]] * d_.cg[c];
    const auto& s = slot_[c];
    if (s[0] >= 0) v[s[0]] += w;
    if (s[1] >= 0) v[s[1]] += w;
    if (s[2] >= 0) v[s[2]] -= w;
    if (s[3] >= 0) v[s[3]] -= w;
  }
  if (a_.rows() > 0) solver_->factorise(a_);
  factorised_ = true;
}

HeadSolution FlowSystem::solve(std::span<const double> head) {
  if (!factorised_) throw std::logic_error("FlowSystem::solve before set_transmissivity");
  const std::size_t n = d_.nodes();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(a_.rows());
  for (std::size_t c = 0; c < d_.couplings(); ++c) {
    const int i = dof_[d_.ci[c]], j = dof_[d_.cj[c]];
    const double w = t_[d_.ce[c]] * d_.cg[c];
    if (i >= 0 && j < 0) b[i] += w * head[d_.cj[c]];
    if (j >= 0 && i < 0) b[j] += w * head[d_.ci[c]];
  }
  HeadSolution s;
  if (a_.rows() > 0) s.report = solver_->solve(b, x_);
  else s.report.solver = solver_->name();
  s.head.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) s.head[i] = fixed_[i] ? head[i] : x_[dof_[i]];
  s.flux.resize(d_.couplings());
  s.reaction.assign(n, 0.0);
  for (std::size_t c = 0; c < d_.couplings(); ++c) {
    const int i = d_.ci[c], j = d_.cj[c];
    const double q = t_[d_.ce[c]] * d_.cg[c] * (s.head[i] - s.head[j]);
    s.flux[c] = q;
    if (fixed_[i]) s.reaction[i] += q;
    if (fixed_[j]) s.reaction[j] -= q;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.reaction[i] > 0) s.inflow += s.reaction[i];
    else s.outflow -= s.reaction[i];
    sum += s.reaction[i];
  }
  s.balance_error = s.inflow > 0 ? std::abs(sum) / s.inflow : 0.0;
  return s;
}

std::size_t FlowSystem::memory_bytes() const {
  return std::size_t(a_.nonZeros()) * (sizeof(double) + sizeof(int)) + std::size_t(a_.cols() + 1) * sizeof(int) +
      slot_.size() * sizeof(slot_[0]) + (dof_.size() + free_.size()) * sizeof(int) + t_.size() * sizeof(double) +
      std::size_t(x_.size()) * sizeof(double);
}

Boundary face_boundary(const Discretisation& d, const std::vector<FaceCondition>& faces, double rho_g) {
  Boundary b;
  const std::size_t n = d.nodes();
  b.fixed.assign(n, 0);
  b.head.assign(n, 0.0);
  b.face.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (const FaceCondition& fc : faces) {
      const int f = int(fc.face);
      if (!(d.node_faces[i] >> f & 1)) continue;
      b.fixed[i] = 1;
      b.face[i] = f;
      b.head[i] = fc.head ? *fc.head : *fc.pressure / rho_g + d.node_xyz[3 * i + 2];
      break;
    }
  return b;
}

Boundary linear_boundary(const Discretisation& d, const Vec3& gradient, const Vec3& centre) {
  Boundary b;
  const std::size_t n = d.nodes();
  b.fixed.assign(n, 0);
  b.head.assign(n, 0.0);
  b.face.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!d.node_faces[i]) continue;
    b.fixed[i] = 1;
    b.face[i] = std::countr_zero(unsigned(d.node_faces[i]));
    b.head[i] = -gradient.dot(d.node(i) - centre);
  }
  return b;
}

}  // namespace talus::flow
