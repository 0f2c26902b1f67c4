#pragma once
// MPI scale-out (SPMD): `mpirun -np N smctune tune|validate ...` starts N copies of the same
// program with the same command line. Every rank parses it and builds the same problem; rank 0
// runs the algorithm and writes every output; the other ranks serve work items:
//
//   rank 0, per batch (BatchEvaluator::RunSerialised):  MPI_Bcast header {run, n, payload bytes}
//                                                       MPI_Bcast payload
//   every rank r of R:  its static share of the items (whole lane groups, ShareBegin), on its
//                       local threads and lanes
//   MPI_Gather of each share's byte count, MPI_Gatherv of the bytes to rank 0, which returns
//   them by item index. A header {stop} ends the servers' loop.
//
// Items are pure functions of (payload, index) and each rank runs the same function, so the
// results are bit-identical for any rank count (and to a run without MPI). Batches from several
// threads of rank 0 (tune --threads with several starts) are serialised by a mutex (MPI is
// initialised with MPI_THREAD_SERIALIZED).
//
// MPI is initialised only when the process was started by an MPI launcher (mpirun / mpiexec /
// srun set OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK), so a plain `smctune ...` never touches
// MPI. Built only when CMake finds MPI (option SMCTUNE_WITH_MPI); without it every function here
// reports one rank and an MPI launch of several ranks is refused.

#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "tuner/batch_evaluator.hpp"

namespace smctune {

/// Initialises MPI for the process's lifetime (if launched by an MPI launcher) and finalises
/// it at destruction. One per process, in SmctuneMain.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  /// Non-empty if the launch cannot work (several ranks without MPI support, no thread level).
  const std::string& error() const { return error_; }

 private:
  std::string error_;
};

/// This process's rank and the world size (0 and 1 without an MPI session).
int MpiRank();
int MpiSize();
/// True if this binary was built with MPI.
bool MpiCompiledIn();
/// Collective: true on every rank iff `ok` on every rank (`ok` itself without MPI).
bool MpiAllOk(bool ok);
/// Collective: runs `setup` (building a command's problem from its arguments) on this rank;
/// if it throws on any rank, every rank throws: its own exception, or an InputError saying that
/// another rank could not set up `what`. So an input error stops every rank before anything is
/// created, and no rank waits for a partner that has given up.
void SetUpOnEveryRank(const std::string& what, const std::function<void()>& setup);

/// The evaluator of an MPI run: Run() stays in this process (on `local`); RunSerialised() on
/// rank 0 spreads the items over every rank (header comment). concurrency() = ranks x local.
class MpiBatchEvaluator final : public BatchEvaluator {
 public:
  explicit MpiBatchEvaluator(std::shared_ptr<const BatchEvaluator> local);
  void Run(std::size_t n, const RangeFn& range) const override { local_->Run(n, range); }
  using BatchEvaluator::RunSerialised;
  std::vector<std::string> RunSerialised(std::size_t n, const std::string& payload,
                                         const SerialRangeFn& range) const override;
  int concurrency() const override { return MpiSize() * local_->concurrency(); }
  int lanes() const override { return local_->lanes(); }
  int processes() const override { return MpiSize(); }
  std::string name() const override;
  /// Ranks != 0: answers batches with `range` until rank 0 calls Stop().
  void Serve(const SerialRangeFn& range) const;
  /// Rank 0: ends the servers' loop (once; later calls do nothing).
  void Stop() const;

 private:
  /// The first item of rank r's static share: the n items cut into groups of lanes(), rank r
  /// taking groups [G r / R, G (r + 1) / R); ShareBegin(n, R) == n.
  std::size_t ShareBegin(std::size_t n, int rank) const;
  /// This rank's share [ShareBegin(n, r), ShareBegin(n, r + 1)) on the local evaluator;
  /// threw[i] marks an item whose result is an exception message.
  std::vector<std::string> RunShare(std::size_t n, const std::string& payload,
                                    const SerialRangeFn& range, std::vector<char>* threw) const;
  std::shared_ptr<const BatchEvaluator> local_;
  mutable std::mutex mu_;
  mutable bool stopped_ = false;
};

/// The evaluator of a command: MpiBatchEvaluator over `threads` local threads when running on
/// several ranks, MakeBatchEvaluator(threads, lanes) otherwise.
std::shared_ptr<const BatchEvaluator> MakeCommandEvaluator(int threads, int lanes = 1);

/// Rank 0: calls Stop() on destruction, so that the servers end however the command ends
/// (an exception included). Does nothing for a non-MPI evaluator.
class MpiStopGuard {
 public:
  explicit MpiStopGuard(const BatchEvaluator* evaluator)
      : mpi_(dynamic_cast<const MpiBatchEvaluator*>(evaluator)) {}
  ~MpiStopGuard() {
    if (mpi_) mpi_->Stop();
  }
  MpiStopGuard(const MpiStopGuard&) = delete;
  MpiStopGuard& operator=(const MpiStopGuard&) = delete;

 private:
  const MpiBatchEvaluator* mpi_;
};

}  // namespace smctune
