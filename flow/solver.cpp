#include "flow/solver.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <cmath>

#include "core/error.hpp"
#include "core/timer.hpp"

namespace talus::flow {

namespace {

class CgSolver final : public LinearSolver {
 public:
  CgSolver(double tol, int max_it) : tol_(tol), max_it_(max_it) {}
  std::string name() const override { return "cg"; }
  void analyse(const SparseMatrix& a) override {
    Stopwatch w;
    cg_.analyzePattern(a);
    analyse_seconds = w.seconds();
  }
  void factorise(const SparseMatrix& a) override {
    Stopwatch w;
    cg_.setTolerance(tol_);
    cg_.setMaxIterations(max_it_ > 0 ? max_it_ : int(std::min<long>(10L * a.rows() + 1000, 2'000'000'000L)));
    cg_.factorize(a);
    if (cg_.preconditioner().info() != Eigen::Success)
      throw NumericalError("the incomplete Cholesky factorisation failed (matrix not positive definite?)");
    factorise_seconds = w.seconds();
  }
  SolveReport solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    Stopwatch w;
    SolveReport r;
    r.solver = name();
    if (b.norm() == 0) {
      x.setZero(b.size());
    } else {
      if (x.size() != b.size()) x.setZero(b.size());
      x = cg_.solveWithGuess(b, x);
      r.iterations = int(cg_.iterations());
      r.residual = cg_.error();
      if (cg_.info() != Eigen::Success || !(r.residual <= tol_) || !x.allFinite())
        throw NumericalError("conjugate gradients did not converge: relative residual " + std::to_string(r.residual) +
                             " after " + std::to_string(r.iterations) + " iterations (tolerance " +
                             std::to_string(tol_) + "); try [flow] solver = \"cholmod\"");
    }
    r.analyse_s = analyse_seconds, r.factorise_s = factorise_seconds, r.solve_s = w.seconds();
    return r;
  }

 private:
  double tol_;
  int max_it_;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>
      cg_;
};

}  // namespace

std::string auto_solver(bool mesh, long unknowns) {
  return mesh && unknowns <= kAutoDirectMaxUnknowns ? "cholmod" : "cg";
}

std::unique_ptr<LinearSolver> make_solver(const std::string& name, double tolerance, int max_iterations) {
  if (name == "cg") return std::make_unique<CgSolver>(tolerance, max_iterations);
  if (name == "cholmod") return make_cholmod_solver();
  throw InputError("unknown solver \"" + name + "\"; expected \"cg\" or \"cholmod\"");
}

}  // namespace talus::flow
