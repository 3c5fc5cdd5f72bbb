#pragma once
/// The linear system of one discretisation with one set of fixed-head nodes. Built once: the matrix
/// pattern, the slot of every coupling in it, and the solver's symbolic analysis. set_transmissivity()
/// then refills the values and refactorises in O(couplings) + one numeric factorisation, so a model whose
/// apertures change between stress states (issue 25) re-solves without rebuilding anything.
///
///   flow::FlowSystem sys(disc, fixed, flow::make_solver("cg", 1e-12, 0));
///   sys.set_transmissivity(t_per_element);       // checks singularity, factorises
///   flow::HeadSolution s = sys.solve(head);      // head: fixed values at fixed nodes
#include <array>
#include <memory>
#include <span>
#include <vector>

#include "flow/discretisation.hpp"
#include "flow/solver.hpp"

namespace talus::flow {

struct HeadSolution {
  std::vector<double> head;      ///< per node [m]
  std::vector<double> flux;      ///< per coupling: flow from ci to cj [m^3/s]
  std::vector<double> reaction;  ///< per node: flow entering the network there (0 at free nodes) [m^3/s]
  double inflow = 0.0;           ///< sum of the positive reactions [m^3/s]
  double outflow = 0.0;          ///< minus the sum of the negative reactions [m^3/s]
  double balance_error = 0.0;    ///< |inflow - outflow| / inflow (0 when nothing flows) [-]
  SolveReport report;
};

class FlowSystem {
 public:
  /// `fixed[n]` != 0: node n has a fixed head. Builds the pattern and analyses it.
  FlowSystem(const Discretisation& d, std::vector<char> fixed, std::unique_ptr<LinearSolver> solver);

  /// Transmissivity per element [m^2/s] (>= 0, finite). Throws NumericalError naming the source fracture
  /// ids when a group of free nodes has no conductive path to a fixed node (a floating cluster, zero
  /// apertures): the system would be singular. Then factorises.
  void set_transmissivity(std::span<const double> per_element);
  /// Solves for `head` (per node; only fixed nodes are read). The previous solution is the CG guess.
  HeadSolution solve(std::span<const double> head);

  long unknowns() const { return long(free_.size()); }
  const SparseMatrix& matrix() const { return a_; }
  const LinearSolver& solver() const { return *solver_; }
  std::size_t memory_bytes() const;  ///< matrix, slots and vectors held [bytes]

 private:
  void check_connected() const;
  const Discretisation& d_;
  std::vector<char> fixed_;
  std::vector<int> dof_;                  ///< node -> unknown, -1 for fixed nodes
  std::vector<int> free_;                 ///< unknown -> node
  std::vector<std::array<int, 4>> slot_;  ///< per coupling: value index of (ii, jj, ij, ji), -1 if absent
  std::vector<double> t_;                 ///< transmissivity per element
  SparseMatrix a_;
  std::unique_ptr<LinearSolver> solver_;
  Eigen::VectorXd x_;
  bool factorised_ = false;
};

/// Fixed-node masks and head values for boundary conditions on box faces.
struct Boundary {
  std::vector<char> fixed;   ///< per node
  std::vector<double> head;  ///< per node [m] (fixed nodes only meaningful)
  std::vector<int> face;     ///< per node: the BoxFace whose condition it takes, -1 if free
};

/// Heads on the faces that have one (first listed wins at shared edges); `rho_g` = density x gravity
/// converts pressures (head = p / (rho g) + z).
Boundary face_boundary(const Discretisation& d, const std::vector<FaceCondition>& faces, double rho_g);
/// Linear head h = -gradient . (x - centre) on every node lying on any box face (tensor runs).
Boundary linear_boundary(const Discretisation& d, const Vec3& gradient, const Vec3& centre);

}  // namespace talus::flow
