// PETSc KSP behind LinearSolver (built with TALUS_PETSC; the only file of flow/ that includes PETSc):
// conjugate gradients with the algebraic multigrid preconditioner GAMG by default, on one rank's
// communicator (PETSC_COMM_SELF): the flow matrix is assembled on rank 0. The PETSc options database is
// read (KSPSetFromOptions), so PETSC_OPTIONS="-ksp_type gmres -pc_type hypre" and the like change the method.
#include <petscksp.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "flow/solver.hpp"
#include "mpi/comm.hpp"

namespace talus::flow {

namespace {

void check(PetscErrorCode rc, const char* what) {
  if (rc == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(rc, &text, nullptr);
  throw std::runtime_error(std::string("PETSc: ") + what + " failed: " + (text ? text : "unknown error"));
}

/// PETSc for this process, started once (it starts MPI when no launcher did) and finalised before MPI.
void ensure_petsc() {
  PetscBool up = PETSC_FALSE;
  check(PetscInitialized(&up), "PetscInitialized");
  if (up) return;
  // PetscInitialize is collective on PETSC_COMM_WORLD; rank 0 alone solves (the other ranks never get here),
  // so PETSc's world is this process. MPI must run before PETSC_COMM_WORLD is set (mpi::finalize ends it).
  int running = 0;
  MPI_Initialized(&running);
  if (!running) {
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("PETSc solver: MPI_Init_thread failed");
  }
  PETSC_COMM_WORLD = MPI_COMM_SELF;
  check(PetscInitializeNoArguments(), "PetscInitialize");
  mpi::at_finalize([] {
    PetscBool finalized = PETSC_FALSE;
    PetscFinalized(&finalized);
    if (!finalized) PetscFinalize();
  });
}

class PetscSolver final : public LinearSolver {
 public:
  PetscSolver(double tol, int max_it, std::string pc) : tol_(tol), max_it_(max_it), pc_(std::move(pc)) {
    ensure_petsc();
  }
  ~PetscSolver() override { release(); }
  std::string name() const override { return "petsc"; }
  void analyse(const SparseMatrix& a) override {
    Stopwatch w;
    if (!a.isCompressed()) throw std::logic_error("PetscSolver: the matrix must be compressed");
    // Column-major storage of a symmetric matrix is its row-major storage: outer index = row pointers.
    rows_.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1);
    cols_.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
    analyse_seconds = w.seconds();
  }
  void factorise(const SparseMatrix& a) override {
    Stopwatch w;
    release();
    const PetscInt n = PetscInt(a.rows());
    values_.assign(a.valuePtr(), a.valuePtr() + a.nonZeros());
    check(MatCreateSeqAIJWithArrays(PETSC_COMM_SELF, n, n, rows_.data(), cols_.data(), values_.data(), &mat_),
          "MatCreateSeqAIJWithArrays");
    check(MatSetOption(mat_, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
    check(MatSetOption(mat_, MAT_SPD, PETSC_TRUE), "MatSetOption");
    check(KSPCreate(PETSC_COMM_SELF, &ksp_), "KSPCreate");
    check(KSPSetOperators(ksp_, mat_, mat_), "KSPSetOperators");
    check(KSPSetType(ksp_, KSPCG), "KSPSetType");
    PC pc;
    check(KSPGetPC(ksp_, &pc), "KSPGetPC");
    check(PCSetType(pc, pc_.c_str()), "PCSetType");
    // The test Eigen's CG makes: |A x - b| / |b| <= tolerance (not the preconditioned residual).
    check(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
    const PetscInt max_it = max_it_ > 0 ? max_it_ : PetscInt(std::min<long>(10L * n + 1000, 2'000'000'000L));
    check(KSPSetTolerances(ksp_, tol_, 0.0, PETSC_DEFAULT, max_it), "KSPSetTolerances");
    check(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE), "KSPSetInitialGuessNonzero");
    check(KSPSetFromOptions(ksp_), "KSPSetFromOptions");
    const PetscErrorCode rc = KSPSetUp(ksp_);
    if (rc != 0) throw NumericalError("PETSc could not set up the " + pc_ + " preconditioner of the flow matrix");
    factorise_seconds = w.seconds();
    a_ = &a;
  }
  SolveReport solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    Stopwatch w;
    SolveReport r;
    r.solver = name();
    if (b.norm() == 0) {
      x.setZero(b.size());
    } else {
      if (x.size() != b.size()) x.setZero(b.size());
      Vec vb, vx;
      check(VecCreateSeqWithArray(PETSC_COMM_SELF, 1, PetscInt(b.size()), const_cast<double*>(b.data()), &vb),
            "VecCreateSeqWithArray");
      check(VecCreateSeqWithArray(PETSC_COMM_SELF, 1, PetscInt(x.size()), x.data(), &vx), "VecCreateSeqWithArray");
      const PetscErrorCode rc = KSPSolve(ksp_, vb, vx);
      KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
      PetscInt its = 0;
      KSPGetConvergedReason(ksp_, &reason);
      KSPGetIterationNumber(ksp_, &its);
      VecDestroy(&vb);
      VecDestroy(&vx);
      r.iterations = int(its);
      r.residual = (*a_ * x - b).norm() / b.norm();
      if (rc != 0 || reason < 0 || !(r.residual <= 10 * tol_) || !x.allFinite())
        throw NumericalError("PETSc KSP (cg + " + pc_ + ") did not converge: " + KSPConvergedReasons[reason] +
                             ", relative residual " + std::to_string(r.residual) + " after " +
                             std::to_string(r.iterations) + " iterations (tolerance " + std::to_string(tol_) +
                             "); try [flow] solver = \"cholmod\"");
    }
    r.analyse_s = analyse_seconds, r.factorise_s = factorise_seconds, r.solve_s = w.seconds();
    return r;
  }

 private:
  void release() {
    if (ksp_) KSPDestroy(&ksp_);
    if (mat_) MatDestroy(&mat_);
  }
  double tol_;
  int max_it_;
  std::string pc_;
  std::vector<PetscInt> rows_, cols_;
  std::vector<PetscScalar> values_;
  Mat mat_ = nullptr;
  KSP ksp_ = nullptr;
  const SparseMatrix* a_ = nullptr;
};

}  // namespace

std::unique_ptr<LinearSolver> make_petsc_solver(double tolerance, int max_iterations) {
  return std::make_unique<PetscSolver>(tolerance, max_iterations, PCGAMG);
}

}  // namespace talus::flow
