#pragma once
/// MPI for Talus (built with TALUS_MPI; docs/performance/distributed.md): the process's MPI environment and
/// Comm over an MPI communicator. The only layer that includes <mpi.h> besides the PETSc solver.
///
///   talus::mpi::Environment mpi_env(argc, argv);   // MPI_Init when started by mpirun / srun
///   const talus::Comm& world = mpi_env.comm();  // all ranks; serial_comm() when MPI is not running
#include <mpi.h>

#include <functional>
#include <optional>
#include <string>

#include "core/comm.hpp"

namespace talus::mpi {

/// The process was started by an MPI launcher (mpirun, mpiexec, srun): its environment names a rank.
bool launched();

/// Comm over a duplicate of an MPI communicator, with a second duplicate for agreements.
class MpiComm final : public Comm {
 public:
  explicit MpiComm(MPI_Comm parent);
  ~MpiComm() override;
  MpiComm(const MpiComm&) = delete;
  MpiComm& operator=(const MpiComm&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string describe() const override;
  void barrier() const override;
  void sum(std::span<double> v) const override;
  void sum(std::span<std::int64_t> v) const override;
  void min(std::span<double> v) const override;
  void max(std::span<double> v) const override;
  void broadcast(Bytes& data, int from) const override;
  std::vector<Bytes> gather(std::span<const std::byte> data, int to) const override;
  std::vector<Bytes> all_gather(std::span<const std::byte> data) const override;
  /// A failed rank waits at most abort_after() seconds (TALUS_MPI_ABORT_AFTER, default 60) for the
  /// others to reach the agreement; past that it calls `abort_report` (if set), prints the failure and
  /// calls MPI_Abort with the failure's exit code, which ends every rank and mpirun with that code.
  /// Ranks that did not fail wait as long as it takes, sleeping between polls (no busy wait).
  std::optional<RankFailure> agree_failure(const std::optional<RankFailure>& local) const override;

  MPI_Comm handle() const { return data_; }
  double abort_after() const { return abort_after_; }
  /// Called on the failed rank before it aborts the job (the CLI writes summary.json from there).
  std::function<void(const RankFailure&)> abort_report;

 private:
  void before_collective() const;
  MPI_Comm data_ = MPI_COMM_NULL, control_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  double abort_after_ = 60.0;
  // Failure injection for the tests of failing ranks (docs/performance/distributed.md): the rank
  // TALUS_FAIL_RANK throws an InputError instead of its TALUS_FAIL_COLLECTIVE-th data collective.
  int fail_at_ = 0;
  mutable int collectives_ = 0;
};

/// MPI for this process. Initialises MPI when launched() or `force` (MPI_THREAD_FUNNELED: only the
/// thread that called it talks MPI; OpenMP threads compute); otherwise the run is serial and MPI is never
/// started (a singleton MPI_Init costs about a second). The destructor runs the at_finalize() hooks and
/// finalises MPI if it is running.
class Environment {
 public:
  Environment(int& argc, char**& argv, bool force = false);
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;
  /// All ranks (MpiComm over MPI_COMM_WORLD), or serial_comm() when MPI was not started.
  const Comm& comm() const;
  /// Ranks of this job on this machine (MPI_COMM_TYPE_SHARED); 1 when serial.
  int local_ranks() const { return local_ranks_; }

 private:
  std::optional<MpiComm> world_;
  int local_ranks_ = 1;
};

/// Runs `hook` before MPI is finalised (PETSc registers PetscFinalize), last registered first.
void at_finalize(std::function<void()> hook);
/// Runs the hooks and finalises MPI if it is running and not yet finalised (Environment's destructor, and at
/// exit for processes without an Environment).
void finalize();

/// The MPI communicator of `c` (its data channel), or MPI_COMM_SELF for a Comm that is not an MpiComm.
MPI_Comm native(const Comm& c);

/// "Open MPI v4.1.4, ..." (MPI_Get_library_version, first line).
std::string library_version();

}  // namespace talus::mpi
