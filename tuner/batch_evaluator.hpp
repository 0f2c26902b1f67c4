#pragma once
// Where independent work items run: one abstraction for "evaluate these N things" so that a
// back-end (or a problem's EvaluateBatch) can hand a whole population to a serial loop, a
// thread pool, MPI ranks (cli/mpi.hpp) and SIMD lanes, with identical results.
//
// Contract (every implementation keeps it, every caller relies on it):
//   * A batch is N items with indices 0..N-1. Item i is a pure function of i and of data the
//     caller owns and does not change while Run() is in progress; it writes only its own
//     result slot (results are collected BY INDEX, e.g. out[i] = f(xs[i])).
//   * The evaluator decides only WHERE and in which grouping items run, never WHAT they
//     compute: the results are bit-identical for every implementation and thread count.
//   * Items are handed out as half-open index ranges [begin, end). A callable may evaluate a
//     range item by item or in lock step (with lanes() > 1 the ranges start on multiples of
//     lanes() and hold whole lane groups but the last). The value of item i must not depend on
//     which range contains it.
//   * Run() returns when every item has finished. Items should not throw (Problem::Evaluate
//     never does); if some do, every other item still runs and Run() rethrows the exception of
//     the lowest-index range that threw.
//
// Adding an implementation:
//   * SIMD lanes: lanes() > 1 (every evaluator here takes it as an option) and ranges of a
//     multiple of that width (the last one may be shorter); a range callable with a vectorised
//     path (SimulationTuningProblem's, through EvaluateRuns) evaluates the lanes together.
//   * Processes (MPI): every process runs the same program (SPMD). Run()'s callable and slots
//     cannot cross a process boundary, so a distributed evaluator runs Run() in its own process
//     only and distributes RunSerialised(): a batch whose shared input is a byte string
//     (payload) and whose item i is a pure function of (payload, i) returning bytes (computed
//     a range at a time, SerialRangeFn). Rank 0
//     sends the payload, every rank computes its static share of items with the same function
//     (the other ranks hold it from building the same problem from the same command line), and
//     rank 0 collects the bytes by index (cli/mpi.hpp). EncodeRun / DecodeRun below are the
//     bytes of one simulation's outcome and metrics.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/simulator.hpp"
#include "objectives/metrics.hpp"
#include "tuner/problem.hpp"

namespace smctune {

class BatchEvaluator {
 public:
  /// Evaluates items [begin, end).
  using RangeFn = std::function<void(std::size_t begin, std::size_t end)>;
  /// Item i of a serialised batch: its result as bytes, a pure function of (payload, i).
  using SerialItemFn = std::function<std::string(const std::string& payload, std::size_t i)>;
  /// Items [begin, end) of a serialised batch at once (a lane-batched callable simulates them
  /// together): element i - begin is item i's bytes, each a pure function of (payload, i).
  using SerialRangeFn = std::function<std::vector<std::string>(const std::string& payload,
                                                               std::size_t begin, std::size_t end)>;
  virtual ~BatchEvaluator() = default;
  /// Runs items 0..n-1 (see the contract above); n == 0 does nothing.
  virtual void Run(std::size_t n, const RangeFn& range) const = 0;
  /// out[i] = item i of `range` for i < n, results by index, bit-identical for every evaluator.
  /// Default: through Run() in this process. A distributed evaluator (cli/mpi.hpp) spreads the
  /// items over processes, each running the same `range`; a range that throws makes the call
  /// rethrow (lowest index first) after every item ran.
  virtual std::vector<std::string> RunSerialised(std::size_t n, const std::string& payload,
                                                 const SerialRangeFn& range) const;
  /// The same for a callable of one item at a time (PerItem).
  std::vector<std::string> RunSerialised(std::size_t n, const std::string& payload,
                                         const SerialItemFn& item) const;
  /// Processes a serialised batch is spread over (MPI ranks); 1 for in-process evaluators.
  virtual int processes() const { return 1; }
  /// Items that may run at the same time (threads x lanes); 1 for the serial evaluator.
  virtual int concurrency() const = 0;
  /// Items a lock-step (SIMD lane) callable evaluates together: > 1 asks callables that can to
  /// simulate up to lanes() consecutive items of a range at once (EvaluateRuns); 1 when items
  /// run one by one. It changes how fast items run, never their results.
  virtual int lanes() const { return 1; }
  virtual std::string name() const = 0;
};

/// The range callable of one-item-at-a-time `item`.
BatchEvaluator::SerialRangeFn PerItem(BatchEvaluator::SerialItemFn item);

/// Runs every item on the calling thread, in index order, as the single range [0, n).
class SerialBatchEvaluator final : public BatchEvaluator {
 public:
  /// lanes >= 1 (1: items one by one; see BatchEvaluator::lanes()).
  explicit SerialBatchEvaluator(int lanes = 1);
  void Run(std::size_t n, const RangeFn& range) const override;
  int concurrency() const override { return 1; }
  int lanes() const override { return lanes_; }
  std::string name() const override;

 private:
  int lanes_;
};

struct ThreadBatchOptions {
  /// Worker threads, >= 1; the calling thread is one of them (threads - 1 are spawned per Run).
  int threads = 2;
  /// kStatic: thread t takes the contiguous block t of ceil(n / threads) items (no shared
  /// counter; best for items of equal cost). kDynamic: threads take ranges of `chunk` items
  /// from a shared counter (best when item costs differ, e.g. failed simulations end early).
  enum class Schedule { kStatic, kDynamic } schedule = Schedule::kDynamic;
  int chunk = 1;  ///< items per range for kDynamic, >= 1 (ranges of chunk x lanes items)
  /// Items a lock-step callable evaluates together (BatchEvaluator::lanes()), 1 ..
  /// kMaxLanesPerRange; the ranges are multiples of it.
  int lanes = 1;
  bool IsValid(std::string* error) const;
};

/// std::thread pool evaluator. Threads are started per Run() call (a batch of simulations costs
/// milliseconds per item, the start-up tens of microseconds) so the evaluator holds no state and
/// Run() may be called from several threads at once.
class ThreadBatchEvaluator final : public BatchEvaluator {
 public:
  /// Throws InputError if the options are invalid (message names the field).
  explicit ThreadBatchEvaluator(ThreadBatchOptions options);
  void Run(std::size_t n, const RangeFn& range) const override;
  int concurrency() const override { return options_.threads; }
  int lanes() const override { return options_.lanes; }
  std::string name() const override;

 private:
  ThreadBatchOptions options_;
};

/// The bytes of one simulation's result as far as costs, constraints and reports use it: the
/// outcome and every metric of the metric table (objectives/metric_table.hpp) with its
/// presence, and the sample count; doubles as their IEEE bytes, so the round trip is exact.
std::string EncodeRun(Outcome outcome, const Metrics& metrics);
/// Inverse of EncodeRun; throws std::runtime_error for bytes EncodeRun did not produce.
void DecodeRun(const std::string& bytes, Outcome* outcome, Metrics* metrics);

/// The largest lanes() an evaluator accepts.
constexpr int kMaxLanesPerRange = 64;

/// The serial evaluator for threads == 1, a dynamic thread pool otherwise (threads >= 1), with
/// `lanes` items per lock-step range (1: one by one; LaneWidth() is the lane kernel's width).
std::unique_ptr<BatchEvaluator> MakeBatchEvaluator(int threads, int lanes = 1);

/// Typed helper: out[i] = problem.Evaluate(xs[i]), run by the evaluator. This is what a
/// Problem::EvaluateBatch override calls when its work items are whole candidates.
std::vector<ProblemEvaluation> EvaluateAll(const Problem& problem,
                                           const std::vector<std::vector<double>>& xs,
                                           const BatchEvaluator& evaluator);

/// A Problem that forwards everything to `inner` but evaluates batches with an evaluator:
/// candidates of one batch run concurrently (each candidate's Evaluate is one work item).
/// Results are identical to inner.EvaluateBatch for any evaluator. The tune driver wraps a
/// problem in it when TuneOptions::batch_threads > 1; `inner` and `evaluator` must outlive it.
///
/// SimulationTuningProblem does not need it: its own EvaluateBatch runs finer work items,
/// (candidate c, scenario s) pairs, index c * S + s, on the evaluator of its TuningSetup, and
/// the tune driver hands batches to it whole (TuneOptions::batch_threads == 1).
class BatchedProblem final : public Problem {
 public:
  BatchedProblem(const Problem& inner, const BatchEvaluator& evaluator)
      : inner_(inner), evaluator_(evaluator) {}
  std::size_t dim() const override { return inner_.dim(); }
  std::vector<double> lower_bounds() const override { return inner_.lower_bounds(); }
  std::vector<double> upper_bounds() const override { return inner_.upper_bounds(); }
  std::size_t num_constraints() const override { return inner_.num_constraints(); }
  std::vector<std::string> extra_names() const override { return inner_.extra_names(); }
  ProblemEvaluation Evaluate(const std::vector<double>& x) const override {
    return inner_.Evaluate(x);
  }
  std::vector<ProblemEvaluation> EvaluateBatch(
      const std::vector<std::vector<double>>& xs) const override {
    return EvaluateAll(inner_, xs, evaluator_);
  }
  bool has_residuals() const override { return inner_.has_residuals(); }
  std::size_t num_residuals() const override { return inner_.num_residuals(); }
  bool Residuals(const std::vector<double>& x, std::vector<double>* r) const override {
    return inner_.Residuals(x, r);
  }

 private:
  const Problem& inner_;
  const BatchEvaluator& evaluator_;
};

}  // namespace smctune
