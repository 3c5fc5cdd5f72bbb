#pragma once
/// Sparse symmetric positive definite solvers behind one interface: the pattern is analysed once
/// (symbolic factorisation, ordering), the values factorised whenever the apertures change, and any
/// number of right-hand sides solved. A PETSc solver would be one more implementation of LinearSolver.
///
///   auto s = flow::make_solver("cg", 1e-12, 0);
///   s->analyse(A); s->factorise(A); flow::SolveReport r = s->solve(b, x);  // x: initial guess in, solution out
#include <Eigen/SparseCore>
#include <memory>
#include <string>

namespace talus::flow {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct SolveReport {
  std::string solver;      ///< "cg" (CG + incomplete Cholesky) or "cholmod"
  int iterations = 0;      ///< CG iterations (0 for the direct solver)
  double residual = 0.0;   ///< |A x - b| / |b| [-]
  double analyse_s = 0.0;  ///< symbolic phase [s]
  double factorise_s = 0.0;
  double solve_s = 0.0;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string name() const = 0;
  /// Symbolic phase on the pattern of `a` (the full symmetric matrix, both triangles stored).
  virtual void analyse(const SparseMatrix& a) = 0;
  /// Numeric phase on `a` (same pattern as analysed). Throws NumericalError if `a` is not positive definite.
  virtual void factorise(const SparseMatrix& a) = 0;
  /// Solves a x = b; `x` holds the initial guess (used by iterative solvers). Throws NumericalError when
  /// an iterative solver does not reach its tolerance, naming the iterations and the residual reached.
  virtual SolveReport solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  /// Times of the last analyse and factorise [s].
  double analyse_seconds = 0.0, factorise_seconds = 0.0;
};

/// "cg" (Eigen conjugate gradients, incomplete Cholesky preconditioner, relative residual `tolerance`,
/// at most `max_iterations`, 0 = 10 n + 1000) or "cholmod" (CHOLMOD simplicial Cholesky, SuiteSparse).
/// Throws InputError for an unknown name.
std::unique_ptr<LinearSolver> make_solver(const std::string& name, double tolerance, int max_iterations);

/// The CHOLMOD solver (flow/solver_cholmod.cpp, the only file that includes SuiteSparse).
std::unique_ptr<LinearSolver> make_cholmod_solver();

/// The solver "auto" stands for (measured in docs/performance/flow.md): "cholmod" for a conforming mesh
/// (a set of planar meshes joined along traces: little fill, and CG+IC slows down at the slivers of
/// grazing traces) up to `kAutoDirectMaxUnknowns` unknowns, "cg" above that (memory); "cg" for a graph
/// (its pipes join far nodes: the Cholesky factor fills in).
inline constexpr long kAutoDirectMaxUnknowns = 4'000'000;
std::string auto_solver(bool mesh, long unknowns);

}  // namespace talus::flow
