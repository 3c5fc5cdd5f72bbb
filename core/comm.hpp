#pragma once
/// The ranks of a distributed run (docs/performance/distributed.md): which rank this process is, the
/// collectives the layers use, and how a failure on one rank reaches every rank. Layers code against
/// Comm; the MPI implementation is mpi/comm.hpp (built with TALUS_MPI), the serial one is serial_comm()
/// here (one rank, every collective the identity), so no layer needs MPI to build.
///
///   const Comm& c = ...;                          // serial_comm(), or the world of an mpi::Environment
///   c.sum(std::span(partial));                    // allreduce in place
///   std::vector<Bytes> parts = c.gather(w.bytes(), 0);  // at rank 0: one buffer per rank, rank order
///   c.agree(error);                               // if any rank failed, every rank throws the same error
///
/// Collectives are called by every rank in the same order. Agreements travel on a channel of their own,
/// so an agreement is never matched with a data collective.
#include <cstdint>
#include <exception>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/bytes.hpp"
#include "core/error.hpp"

namespace talus {

/// A failure as it travels between ranks: the exception's kind and parts, and where it happened.
struct RankFailure {
  enum class Kind : std::int32_t { Input = 0, Numerical = 1, Other = 2 };
  Kind kind = Kind::Other;
  std::string file, key;               ///< InputError's file and dotted key (empty for the other kinds)
  std::int32_t line = 0;               ///< InputError's line (0 when unknown)
  std::string message;                 ///< InputError::message(), or what() for the other kinds
  std::int32_t rank = 0;               ///< the lowest rank that failed
  std::int32_t failed = 1, ranks = 1;  ///< how many ranks failed at that agreement, of how many

  /// The failure held by `e` (an InputError, NumericalError or any other std::exception).
  static RankFailure from(const std::exception_ptr& e, int rank, int ranks) {
    RankFailure f;
    f.rank = rank, f.ranks = ranks;
    try {
      std::rethrow_exception(e);
    } catch (const InputError& x) {
      f.kind = Kind::Input, f.file = x.file(), f.key = x.key(), f.line = x.line(), f.message = x.message();
    } catch (const NumericalError& x) {
      f.kind = Kind::Numerical, f.message = x.what();
    } catch (const std::exception& x) {
      f.message = x.what();
    } catch (...) {
      f.message = "unknown exception";
    }
    return f;
  }
  /// The message every rank reports: the failing rank's, with "rank R of N: " ahead of it when not every
  /// rank failed (an error every rank met, such as a bad key, reads as in a serial run).
  std::string located_message() const {
    return failed < ranks ? "rank " + std::to_string(rank) + " of " + std::to_string(ranks) + ": " + message : message;
  }
  /// Throws the failure as the exception it was (InputError, NumericalError, std::runtime_error).
  [[noreturn]] void raise() const {
    if (kind == Kind::Input) throw InputError(file, line, key, located_message());
    if (kind == Kind::Numerical) throw NumericalError(located_message());
    throw std::runtime_error(located_message());
  }
  /// The exit code of the CLI for this kind (docs/cli.md): 2 bad input, 3 numerical failure, 1 other.
  int exit_code() const { return kind == Kind::Input ? 2 : kind == Kind::Numerical ? 3 : 1; }

  Bytes encode() const {
    ByteWriter w;
    w.put(kind), w.put(file), w.put(key), w.put(line), w.put(message), w.put(rank), w.put(failed), w.put(ranks);
    return w.take();
  }
  static RankFailure decode(std::span<const std::byte> b) {
    ByteReader r(b);
    RankFailure f;
    f.kind = r.get<Kind>(), f.file = r.get<std::string>(), f.key = r.get<std::string>();
    f.line = r.get<std::int32_t>(), f.message = r.get<std::string>();
    f.rank = r.get<std::int32_t>(), f.failed = r.get<std::int32_t>(), f.ranks = r.get<std::int32_t>();
    return f;
  }
};

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool root() const { return rank() == 0; }
  /// "serial", or the MPI library and the number of ranks.
  virtual std::string describe() const = 0;

  // ---- collectives (every rank, same order) ----
  virtual void barrier() const = 0;
  /// Element-wise sum / min / max over the ranks, in place. Sums of doubles are taken in rank order
  /// on every rank alike (one reduction), so every rank gets bitwise the same result.
  virtual void sum(std::span<double> v) const = 0;
  virtual void sum(std::span<std::int64_t> v) const = 0;
  virtual void min(std::span<double> v) const = 0;
  virtual void max(std::span<double> v) const = 0;
  /// `data` of rank `from` on every rank.
  virtual void broadcast(Bytes& data, int from) const = 0;
  /// At rank `to`: every rank's `data`, in rank order; elsewhere: empty.
  virtual std::vector<Bytes> gather(std::span<const std::byte> data, int to) const = 0;
  /// Every rank's `data`, in rank order, on every rank.
  virtual std::vector<Bytes> all_gather(std::span<const std::byte> data) const = 0;

  // ---- failures ----
  /// Agreement point: every rank passes its failure (nullopt when it did not fail) and gets the
  /// failure of the lowest failing rank, or nullopt when no rank failed. A rank that failed waits a
  /// bounded time for the others (they may be inside a collective it left); past it the job is aborted
  /// with the failure's exit code (mpi/comm.hpp).
  virtual std::optional<RankFailure> agree_failure(const std::optional<RankFailure>& local) const = 0;

  /// agree_failure() for an exception: returns when no rank failed; otherwise every rank throws the
  /// agreed failure. After that the run is over: failure_agreed() is true and no rank agrees again.
  void agree(const std::exception_ptr& local) const {
    if (!local && size() == 1) return;
    std::optional<RankFailure> mine;
    if (local) {
      if (size() == 1) std::rethrow_exception(local);  // the serial error as it was
      mine = RankFailure::from(local, rank(), size());
    }
    if (const std::optional<RankFailure> f = agree_failure(mine)) {
      failure_agreed_ = true;
      f->raise();
    }
  }
  /// Runs `work` on this rank, then agrees: when it throws on any rank, every rank throws the same error
  /// (a failure an inner agreement already shared passes through untouched).
  template <class F>
  void collectively(F&& work) const {
    try {
      work();
    } catch (...) {
      if (failure_agreed_) throw;
      agree(std::current_exception());
      throw;  // one rank: agree() rethrew; unreachable otherwise
    }
    agree(nullptr);
  }
  /// A failure has been agreed: every rank knows it and is winding down.
  bool failure_agreed() const { return failure_agreed_; }

 protected:
  mutable bool failure_agreed_ = false;
};

/// One rank, every collective the identity.
class SerialComm final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::string describe() const override { return "serial"; }
  void barrier() const override {}
  void sum(std::span<double>) const override {}
  void sum(std::span<std::int64_t>) const override {}
  void min(std::span<double>) const override {}
  void max(std::span<double>) const override {}
  void broadcast(Bytes&, int) const override {}
  std::vector<Bytes> gather(std::span<const std::byte> d, int) const override { return {Bytes(d.begin(), d.end())}; }
  std::vector<Bytes> all_gather(std::span<const std::byte> d) const override { return {Bytes(d.begin(), d.end())}; }
  std::optional<RankFailure> agree_failure(const std::optional<RankFailure>& local) const override { return local; }
};

inline const Comm& serial_comm() {
  static const SerialComm c;
  return c;
}

}  // namespace talus
