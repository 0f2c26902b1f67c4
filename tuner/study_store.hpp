#pragma once
// A study store: every evaluation of a tuning run recorded as it happens in an SQLite database
// (WAL journal, one transaction per batch of evaluations), so that an interrupted study can be
// resumed and a killed one loses at most the batch in flight.
//
// Resuming replays: the tuning run is started again from the beginning with the same inputs and
// seed, and every evaluation the store already holds is answered from it instead of being
// simulated. The algorithms are deterministic given their seed and the values they are shown,
// and a stored evaluation is bit-identical to a fresh one (the simulation is deterministic and
// the store keeps doubles as their IEEE bytes), so a resumed run walks the same path as an
// uninterrupted one and ends with the same result; only the evaluations past the interruption
// cost simulations. Evaluations are keyed by the exact bytes of the point x (and the kind:
// cost/constraints or least-squares residuals), so the key needs neither the start nor the order
// in which threads finished.
//
// Layout (schema 2):
//   meta(key TEXT PRIMARY KEY, value TEXT, checksum INTEGER)
//                                            "schema", "command" (JSON array of the tune
//                                            command's arguments), "inputs" (resolved inputs,
//                                            JSON), "status" (running | interrupted | done),
//                                            "evaluations" and "history_rows" (row counts)
//   evaluations(id INTEGER PRIMARY KEY, kind INTEGER, x BLOB, value BLOB, checksum INTEGER)
//     kind 0: value = ProblemEvaluation (ok, failure, cost, constraints, extras)
//     kind 1: value = residuals (empty blob: the point could not be evaluated)
//   history(start INTEGER, idx INTEGER, stage INTEGER, vals BLOB, eval BLOB,
//           accepted_best INTEGER, artefact INTEGER, wall_seconds REAL, checksum INTEGER,
//           PRIMARY KEY(start, idx))
//     the run's evaluations in order (tuner/tune.hpp HistoryRow: free parameters in gain
//     units, the ProblemEvaluation as above), written when the run ends (SetHistory; a resumed
//     run replaces it with its full replayed history); meta "history_columns" holds the names
//     of vals and of the evaluation's extras. history.csv is its export (HistoryCsv in
//     tuner/tune_report.hpp).
//
// Nothing damaged is replayed. Every row carries a checksum (FNV-1a/64 over its fields); each
// batch writes its rows and the new row count in one transaction and then checkpoints the WAL,
// so a lost or damaged -wal file loses at most the batch in flight. Opening runs SQLite's
// quick_check and verifies every row's checksum and both row counts: a mismatch is an
// InputError naming the row. Every SQLite call's result is checked. A store of schema 1 (no
// checksums) is refused. Connections wait up to 30 s for another's lock (MPI ranks open the
// store together).

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "tuner/problem.hpp"
#include "tuner/tune.hpp"

struct sqlite3;

namespace smctune {

class StudyStatement;

class StudyStore {
 public:
  /// Opens (creating if needed) the database at path. Throws InputError naming the path.
  explicit StudyStore(const std::string& path);
  ~StudyStore();
  StudyStore(const StudyStore&) = delete;
  StudyStore& operator=(const StudyStore&) = delete;

  const std::string& path() const { return path_; }
  std::optional<std::string> GetMeta(const std::string& key) const;
  void SetMeta(const std::string& key, const std::string& value);

  /// Stored evaluation at x, if any.
  std::optional<ProblemEvaluation> FindEvaluation(const std::vector<double>& x) const;
  std::optional<std::vector<double>> FindResiduals(const std::vector<double>& x, bool* ok) const;
  /// Records an evaluation; written with the next batch. Thread-safe. Never throws on a write
  /// failure: the evaluation itself is sound, so the failure is kept (write_failure()), the
  /// on-failure callback is called once and nothing more is written; the caller stops the run.
  void AddEvaluation(const std::vector<double>& x, const ProblemEvaluation& e);
  void AddResiduals(const std::vector<double>& x, bool ok, const std::vector<double>& r);
  /// Writes the pending batch in one transaction. Thread-safe. Throws InputError (the store's
  /// path and SQLite's error) if this or an earlier write failed.
  void Flush();
  /// The first write failure ("study store PATH: cannot record evaluations: <SQLite's error>"),
  /// if any. Every batch committed before it stays in the store, so the study can be resumed.
  std::optional<std::string> write_failure() const;
  /// Called (once, under the store's lock: keep it short) when a write fails.
  void SetOnWriteFailure(std::function<void()> f);

  /// The history table: column names of the free parameters (HistoryRow::values) and of the
  /// evaluations' extras (Problem::extra_names), and the rows ordered by (start, index).
  struct History {
    std::vector<std::string> parameters, extras;
    std::vector<HistoryRow> rows;
  };
  /// Replaces the history table with h (one transaction). Throws InputError.
  void SetHistory(const History& h);
  /// The history table (empty if none was written). Throws InputError if it is unreadable.
  History GetHistory() const;

  /// Evaluations held (stored and pending), and how many were loaded when the store was opened.
  long size() const;
  long loaded() const { return loaded_; }
  /// Rows per transaction (>= 1; default 16).
  void set_batch_rows(int n) { batch_rows_ = n < 1 ? 1 : n; }

  /// Test hook: once `count` evaluations have been added in this process, raise `signal` (after
  /// flushing when flush_first). Used to interrupt a study at a deterministic point.
  void SetInterruptHook(long count, int signal, bool flush_first);
  /// Test hook: once `count` evaluations have been added in this process, cap the database at
  /// its current size (PRAGMA max_page_count), so that a later batch fails with SQLite's own
  /// "database or disk is full", as on a full disk.
  void SetFullHook(long count);

 private:
  struct Row {
    int kind;
    std::string x, value;
  };
  void AddRow(int kind, const std::vector<double>& x, std::string value);
  void FlushLocked();
  void Exec(const char* sql);
  /// Copies the WAL into the database file (after every batch and meta write).
  void Checkpoint();
  std::optional<std::string> GetMetaLocked(const std::string& key) const;
  void PutMetaLocked(const std::string& key, const std::string& value);
  /// Reads the history table, checking each row's checksum and the row count (h may be null:
  /// check only). Throws InputError naming a damaged row.
  void ReadHistory(History* h) const;
  /// One transaction: `first` (if any), then the statement `sql` once per row i in 0..n-1 with
  /// bind(statement, i) setting its parameters, then `also` (if any), then a checkpoint; rolled
  /// back, and InputError naming `what`, if any step fails.
  void InsertAll(const char* sql, std::size_t n,
                 const std::function<void(StudyStatement&, std::size_t)>& bind,
                 const std::string& what, const char* first = nullptr,
                 const std::function<void()>& also = nullptr);

  std::string path_;
  sqlite3* db_ = nullptr;
  mutable std::mutex mu_;
  std::unordered_map<std::string, std::string> cache_[2];
  std::vector<Row> pending_;
  int batch_rows_ = 16;
  long loaded_ = 0, added_ = 0, stored_ = 0;  // stored_: rows in the evaluations table
  long hook_count_ = 0;
  int hook_signal_ = 0;
  bool hook_flush_ = false;
  long full_hook_count_ = 0;
  std::string write_failure_;
  std::function<void()> on_write_failure_;
};

/// A Problem that answers from a study store where it can and records everything it computes.
class CachedProblem final : public Problem {
 public:
  CachedProblem(const Problem& inner, StudyStore* store) : inner_(inner), store_(store) {}
  std::size_t dim() const override { return inner_.dim(); }
  std::vector<double> lower_bounds() const override { return inner_.lower_bounds(); }
  std::vector<double> upper_bounds() const override { return inner_.upper_bounds(); }
  std::size_t num_constraints() const override { return inner_.num_constraints(); }
  std::vector<std::string> extra_names() const override { return inner_.extra_names(); }
  ProblemEvaluation Evaluate(const std::vector<double>& x) const override;
  /// Answers the stored points from the store and passes the others to inner.EvaluateBatch as
  /// one batch (in their order), recording each; result i equals Evaluate(xs[i]).
  std::vector<ProblemEvaluation> EvaluateBatch(
      const std::vector<std::vector<double>>& xs) const override;
  bool has_residuals() const override { return inner_.has_residuals(); }
  std::size_t num_residuals() const override { return inner_.num_residuals(); }
  bool Residuals(const std::vector<double>& x, std::vector<double>* r) const override;
  /// Evaluations answered from the store so far.
  long hits() const { return hits_.load(); }
  /// Evaluations computed by the inner problem (and recorded) so far.
  long misses() const { return misses_.load(); }

 private:
  const Problem& inner_;
  StudyStore* store_;
  mutable std::atomic<long> hits_{0}, misses_{0};
};

}  // namespace smctune
