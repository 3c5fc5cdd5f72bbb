#include "mpi/comm.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/timer.hpp"

namespace talus::mpi {

namespace {

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int n = 0;
  MPI_Error_string(rc, text, &n);
  throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(text, std::size_t(n)));
}

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return end && *end == 0 ? int(x) : fallback;
}

/// Waits for `request`, sleeping between tests (1 ms growing to 20 ms): ranks idle at an agreement
/// leave the cores to the ranks still computing. Returns false when `limit` seconds pass first.
bool wait(MPI_Request& request, double limit) {
  Stopwatch w;
  auto nap = std::chrono::microseconds(1000);
  for (;;) {
    int done = 0;
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return true;
    if (w.seconds() > limit) return false;
    std::this_thread::sleep_for(nap);
    nap = std::min(nap * 2, std::chrono::microseconds(20000));
  }
}

std::vector<std::function<void()>>& hooks() {
  static std::vector<std::function<void()>> h;
  return h;
}

/// Finalises at exit what a process without an Environment started (PETSc started by a solver in a test).
struct FinalizeAtExit {
  ~FinalizeAtExit() { finalize(); }
};

template <class T>
void allreduce(std::span<T> v, MPI_Datatype type, MPI_Op op, MPI_Comm c) {
  if (v.empty()) return;
  check(MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), type, op, c), "MPI_Allreduce");
}

}  // namespace

bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

MpiComm::MpiComm(MPI_Comm parent) {
  check(MPI_Comm_dup(parent, &data_), "MPI_Comm_dup");
  check(MPI_Comm_dup(parent, &control_), "MPI_Comm_dup");
  MPI_Comm_rank(data_, &rank_);
  MPI_Comm_size(data_, &size_);
  if (const char* v = std::getenv("TALUS_MPI_ABORT_AFTER"))
    if (const double s = std::atof(v); s > 0) abort_after_ = s;
  if (env_int("TALUS_FAIL_RANK", -1) == rank_) fail_at_ = env_int("TALUS_FAIL_COLLECTIVE", 0);
}

MpiComm::~MpiComm() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  MPI_Comm_free(&data_);
  MPI_Comm_free(&control_);
}

std::string MpiComm::describe() const { return library_version() + ", " + std::to_string(size_) + " ranks"; }

void MpiComm::before_collective() const {
  if (fail_at_ > 0 && ++collectives_ == fail_at_)
    throw InputError("", 0, "",
                     "failure injected on rank " + std::to_string(rank_) + " at its data collective " +
                         std::to_string(fail_at_) + " (TALUS_FAIL_RANK, TALUS_FAIL_COLLECTIVE)");
}

void MpiComm::barrier() const {
  before_collective();
  check(MPI_Barrier(data_), "MPI_Barrier");
}

void MpiComm::sum(std::span<double> v) const {
  // Every rank's values, added in rank order: the same bits on every rank, whatever MPI's reduction tree.
  before_collective();
  if (v.empty()) return;
  std::vector<double> all(v.size() * std::size_t(size_));
  check(MPI_Allgather(v.data(), int(v.size()), MPI_DOUBLE, all.data(), int(v.size()), MPI_DOUBLE, data_),
        "MPI_Allgather");
  for (std::size_t i = 0; i < v.size(); ++i) {
    double s = 0.0;
    for (int r = 0; r < size_; ++r) s += all[std::size_t(r) * v.size() + i];
    v[i] = s;
  }
}

void MpiComm::sum(std::span<std::int64_t> v) const {
  before_collective();
  allreduce(v, MPI_INT64_T, MPI_SUM, data_);
}
void MpiComm::min(std::span<double> v) const {
  before_collective();
  allreduce(v, MPI_DOUBLE, MPI_MIN, data_);
}
void MpiComm::max(std::span<double> v) const {
  before_collective();
  allreduce(v, MPI_DOUBLE, MPI_MAX, data_);
}

void MpiComm::broadcast(Bytes& data, int from) const {
  before_collective();
  std::uint64_t n = data.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, from, data_), "MPI_Bcast");
  data.resize(n);
  if (n) check(MPI_Bcast(data.data(), int(n), MPI_BYTE, from, data_), "MPI_Bcast");
}

std::vector<Bytes> MpiComm::gather(std::span<const std::byte> data, int to) const {
  before_collective();
  if (data.size() > std::size_t(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI gather: a message above 2 GiB");
  const int n = int(data.size());
  std::vector<int> counts(rank_ == to ? size_ : 0), offsets;
  check(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, to, data_), "MPI_Gather");
  std::vector<Bytes> out;
  Bytes all;
  if (rank_ == to) {
    offsets.resize(std::size_t(size_));
    long total = 0;
    for (int r = 0; r < size_; ++r) offsets[r] = int(total), total += counts[r];
    if (total > long(std::numeric_limits<int>::max())) throw std::runtime_error("MPI gather: above 2 GiB in all");
    all.resize(std::size_t(total));
  }
  check(MPI_Gatherv(data.data(), n, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, to, data_),
        "MPI_Gatherv");
  if (rank_ == to)
    for (int r = 0; r < size_; ++r) out.emplace_back(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
  return out;
}

std::vector<Bytes> MpiComm::all_gather(std::span<const std::byte> data) const {
  before_collective();
  const int n = int(data.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, data_), "MPI_Allgather");
  long total = 0;
  for (int r = 0; r < size_; ++r) offsets[r] = int(total), total += counts[r];
  Bytes all(static_cast<std::size_t>(total));
  check(MPI_Allgatherv(data.data(), n, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, data_),
        "MPI_Allgatherv");
  std::vector<Bytes> out;
  for (int r = 0; r < size_; ++r) out.emplace_back(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
  return out;
}

std::optional<RankFailure> MpiComm::agree_failure(const std::optional<RankFailure>& local) const {
  // 1. The lowest failing rank (size_ when none failed), without blocking.
  const int mine = local ? rank_ : size_;
  int lowest = size_;
  MPI_Request req;
  check(MPI_Iallreduce(&mine, &lowest, 1, MPI_INT, MPI_MIN, control_, &req), "MPI_Iallreduce");
  // A rank that failed cannot know whether the others are on their way here or stuck in a collective it
  // left: it waits abort_after_ seconds, then ends the job.
  if (!wait(req, local ? abort_after_ : 1e300)) {
    RankFailure f = *local;
    f.failed = 1;
    if (abort_report) abort_report(f);
    std::fprintf(stderr,
                 "talus: rank %d of %d failed and the other ranks did not reach the agreement within %g s "
                 "(TALUS_MPI_ABORT_AFTER): aborting the job\ntalus: %s\n",
                 rank_, size_, abort_after_, f.located_message().c_str());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, f.exit_code());
  }
  if (lowest >= size_) return std::nullopt;
  // 2. How many failed: every rank that failed contributed one; a second (blocking) reduction.
  int count = local ? 1 : 0, total = 0;
  check(MPI_Allreduce(&count, &total, 1, MPI_INT, MPI_SUM, control_), "MPI_Allreduce");
  // 3. The failure of the lowest failing rank, to every rank.
  Bytes b = rank_ == lowest ? local->encode() : Bytes{};
  std::uint64_t n = b.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, lowest, control_), "MPI_Bcast");
  b.resize(n);
  check(MPI_Bcast(b.data(), int(n), MPI_BYTE, lowest, control_), "MPI_Bcast");
  RankFailure f = RankFailure::decode(b);
  f.rank = lowest, f.failed = total, f.ranks = size_;
  return f;
}

Environment::Environment(int& argc, char**& argv, bool force) {
  int running = 0;
  MPI_Initialized(&running);
  if (!running && !(force || launched())) return;
  if (!running) {
    int provided = 0;
    check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  }
  world_.emplace(MPI_COMM_WORLD);
  MPI_Comm local;
  check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local), "MPI_Comm_split_type");
  MPI_Comm_size(local, &local_ranks_);
  MPI_Comm_free(&local);
}

Environment::~Environment() {
  world_.reset();
  finalize();
}

const Comm& Environment::comm() const { return world_ ? static_cast<const Comm&>(*world_) : serial_comm(); }

void at_finalize(std::function<void()> hook) {
  static FinalizeAtExit at_exit;
  hooks().push_back(std::move(hook));
}

void finalize() {
  auto& h = hooks();
  while (!h.empty()) {
    std::function<void()> f = std::move(h.back());
    h.pop_back();
    f();
  }
  int running = 0, finalized = 0;
  MPI_Initialized(&running);
  MPI_Finalized(&finalized);
  if (running && !finalized) MPI_Finalize();
}

MPI_Comm native(const Comm& c) {
  if (const auto* m = dynamic_cast<const MpiComm*>(&c)) return m->handle();
  return MPI_COMM_SELF;
}

std::string library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int n = 0;
  MPI_Get_library_version(text, &n);
  std::string s(text, std::size_t(n));
  if (const auto cut = s.find_first_of(",\n"); cut != std::string::npos) s.resize(cut);
  return s;
}

}  // namespace talus::mpi
