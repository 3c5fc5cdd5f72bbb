// CHOLMOD (SuiteSparse) Cholesky through Eigen's CholmodSupport; the only SuiteSparse user. Simplicial, not
// supernodal: with the reference BLAS of a default Debian install the supernodal factorisation of flow
// meshes is slower (143k unknowns 0.90 s against 0.57 s CPU; 435k 3.41 s against 2.82 s; docs/performance/flow.md).
#include <Eigen/CholmodSupport>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "flow/solver.hpp"

namespace talus::flow {

namespace {

class CholmodSolver final : public LinearSolver {
 public:
  std::string name() const override { return "cholmod"; }
  void analyse(const SparseMatrix& a) override {
    Stopwatch w;
    llt_.analyzePattern(a);
    analyse_seconds = w.seconds();
  }
  void factorise(const SparseMatrix& a) override {
    Stopwatch w;
    llt_.factorize(a);
    if (llt_.info() != Eigen::Success)
      throw NumericalError("CHOLMOD could not factorise the flow matrix (not positive definite)");
    factorise_seconds = w.seconds();
    a_ = &a;
  }
  SolveReport solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    Stopwatch w;
    SolveReport r;
    r.solver = name();
    x = llt_.solve(b);
    if (llt_.info() != Eigen::Success || !x.allFinite()) throw NumericalError("CHOLMOD solve failed");
    const double nb = b.norm();
    r.residual = nb > 0 ? (*a_ * x - b).norm() / nb : 0.0;
    r.analyse_s = analyse_seconds, r.factorise_s = factorise_seconds, r.solve_s = w.seconds();
    return r;
  }

 private:
  Eigen::CholmodSimplicialLLT<SparseMatrix, Eigen::Lower> llt_;
  const SparseMatrix* a_ = nullptr;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver() { return std::make_unique<CholmodSolver>(); }

}  // namespace talus::flow
