#include "tuner/study_store.hpp"

#include <sqlite3.h>

#include <csignal>
#include <cstring>
#include <functional>

#include "core/math.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

// ---- value encoding: doubles as their IEEE bytes, so a stored value replays bit for bit ------

void PutU32(std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); }
void PutDoubles(std::string& s, const std::vector<double>& v) {
  PutU32(s, static_cast<std::uint32_t>(v.size()));
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  std::uint32_t U32() {
    std::uint32_t v = 0;
    Take(&v, 4);
    return v;
  }
  double Double() {
    double v = 0.0;
    Take(&v, sizeof v);
    return v;
  }
  std::vector<double> Doubles() {
    std::vector<double> v(U32());
    Take(v.data(), v.size() * sizeof(double));
    return v;
  }
  std::string String() {
    std::string v(U32(), '\0');
    Take(v.data(), v.size());
    return v;
  }

 private:
  void Take(void* out, std::size_t n) {
    if (pos_ + n > s_.size()) throw InputError("study store: a stored evaluation is truncated");
    if (n == 0) return;  // out may be the null data() of an empty vector (memcpy wants non-null)
    std::memcpy(out, s_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& s_;
  std::size_t pos_ = 0;
};

std::string EncodeEvaluation(const ProblemEvaluation& e) {
  std::string s;
  s.push_back(e.ok ? 1 : 0);
  PutU32(s, static_cast<std::uint32_t>(e.failure.size()));
  s += e.failure;
  s.append(reinterpret_cast<const char*>(&e.cost), sizeof e.cost);
  PutDoubles(s, e.constraints);
  PutDoubles(s, e.extras);
  return s;
}

ProblemEvaluation DecodeEvaluation(const std::string& s) {
  if (s.empty()) throw InputError("study store: a stored evaluation is empty");
  ProblemEvaluation e;
  e.ok = s[0] != 0;
  const std::string rest = s.substr(1);
  Reader r(rest);
  e.failure = r.String();
  e.cost = r.Double();
  e.constraints = r.Doubles();
  e.extras = r.Doubles();
  return e;
}

std::string Key(const std::vector<double>& x) {
  return std::string(reinterpret_cast<const char*>(x.data()), x.size() * sizeof(double));
}

}  // namespace

StudyStore::StudyStore(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError("cannot open study store " + path + ": " + why);
  }
  try {
    // WAL: readers never block the writer and a crash leaves every committed batch intact;
    // synchronous=NORMAL keeps WAL's durability for committed transactions on process death.
    Exec("PRAGMA journal_mode=WAL");
    Exec("PRAGMA synchronous=NORMAL");
    Exec("CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL)");
    Exec(
        "CREATE TABLE IF NOT EXISTS evaluations(id INTEGER PRIMARY KEY, kind INTEGER NOT NULL, "
        "x BLOB NOT NULL, value BLOB NOT NULL)");
    Exec(
        "CREATE TABLE IF NOT EXISTS history(start INTEGER NOT NULL, idx INTEGER NOT NULL, "
        "stage INTEGER NOT NULL, vals BLOB NOT NULL, eval BLOB NOT NULL, "
        "accepted_best INTEGER NOT NULL, artefact INTEGER NOT NULL, wall_seconds REAL NOT NULL, "
        "PRIMARY KEY(start, idx))");
    const auto schema = GetMeta("schema");
    if (schema && *schema != "1")
      throw InputError("study store " + path + " has schema " + *schema + ", expected 1");
    if (!schema) SetMeta("schema", "1");
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(db_, "SELECT kind, x, value FROM evaluations ORDER BY id", -1, &st, nullptr);
    while (sqlite3_step(st) == SQLITE_ROW) {
      const int kind = sqlite3_column_int(st, 0);
      if (kind != 0 && kind != 1) continue;
      const auto* xb = static_cast<const char*>(sqlite3_column_blob(st, 1));
      const auto* vb = static_cast<const char*>(sqlite3_column_blob(st, 2));
      std::string x(xb ? xb : "", static_cast<std::size_t>(sqlite3_column_bytes(st, 1)));
      std::string v(vb ? vb : "", static_cast<std::size_t>(sqlite3_column_bytes(st, 2)));
      cache_[kind].emplace(std::move(x), std::move(v));
      ++loaded_;
    }
    sqlite3_finalize(st);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

StudyStore::~StudyStore() {
  try {
    Flush();
  } catch (...) {
  }
  // Closing the last connection checkpoints the WAL into the database file.
  if (db_) sqlite3_close(db_);
}

void StudyStore::Exec(const char* sql) {
  char* msg = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    const std::string why = msg ? msg : "unknown error";
    sqlite3_free(msg);
    throw InputError("study store " + path_ + ": " + why);
  }
}

std::optional<std::string> StudyStore::GetMeta(const std::string& key) const {
  std::lock_guard<std::mutex> lk(mu_);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db_, "SELECT value FROM meta WHERE key = ?1", -1, &st, nullptr);
  sqlite3_bind_text(st, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  std::optional<std::string> out;
  if (sqlite3_step(st) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  return out;
}

void StudyStore::SetMeta(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lk(mu_);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?1, ?2)", -1, &st,
                     nullptr);
  sqlite3_bind_text(st, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 2, value.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE)
    throw InputError("study store " + path_ + ": cannot write " + key + ": " + sqlite3_errmsg(db_));
}

std::optional<ProblemEvaluation> StudyStore::FindEvaluation(const std::vector<double>& x) const {
  std::lock_guard<std::mutex> lk(mu_);
  const auto it = cache_[0].find(Key(x));
  if (it == cache_[0].end()) return std::nullopt;
  return DecodeEvaluation(it->second);
}

std::optional<std::vector<double>> StudyStore::FindResiduals(const std::vector<double>& x,
                                                             bool* ok) const {
  std::lock_guard<std::mutex> lk(mu_);
  const auto it = cache_[1].find(Key(x));
  if (it == cache_[1].end()) return std::nullopt;
  *ok = !it->second.empty();
  if (!*ok) return std::vector<double>{};
  Reader r(it->second);
  return r.Doubles();
}

void StudyStore::AddEvaluation(const std::vector<double>& x, const ProblemEvaluation& e) {
  AddRow(0, x, EncodeEvaluation(e));
}

void StudyStore::AddResiduals(const std::vector<double>& x, bool ok, const std::vector<double>& r) {
  std::string v;
  if (ok) PutDoubles(v, r);
  AddRow(1, x, std::move(v));
}

void StudyStore::AddRow(int kind, const std::vector<double>& x, std::string value) {
  int raise_signal = 0;
  {
    std::lock_guard<std::mutex> lk(mu_);
    const std::string key = Key(x);
    if (!cache_[kind].emplace(key, value).second) return;  // already held
    pending_.push_back({kind, key, std::move(value)});
    ++added_;
    if (static_cast<int>(pending_.size()) >= batch_rows_) FlushLocked();
    if (full_hook_count_ > 0 && added_ == full_hook_count_) {
      sqlite3_stmt* st = nullptr;
      long pages = 0;
      if (sqlite3_prepare_v2(db_, "PRAGMA page_count", -1, &st, nullptr) == SQLITE_OK &&
          sqlite3_step(st) == SQLITE_ROW)
        pages = static_cast<long>(sqlite3_column_int64(st, 0));
      sqlite3_finalize(st);
      Exec(("PRAGMA max_page_count = " + std::to_string(pages)).c_str());
    }
    if (hook_signal_ != 0 && added_ == hook_count_) {
      if (hook_flush_) FlushLocked();
      raise_signal = hook_signal_;
    }
  }
  if (raise_signal != 0) std::raise(raise_signal);
}

void StudyStore::Flush() {
  std::lock_guard<std::mutex> lk(mu_);
  FlushLocked();
  if (!write_failure_.empty()) throw InputError(write_failure_);
}

std::optional<std::string> StudyStore::write_failure() const {
  std::lock_guard<std::mutex> lk(mu_);
  if (write_failure_.empty()) return std::nullopt;
  return write_failure_;
}

void StudyStore::SetOnWriteFailure(std::function<void()> f) {
  std::lock_guard<std::mutex> lk(mu_);
  on_write_failure_ = std::move(f);
}

void StudyStore::InsertAll(const char* sql, std::size_t n,
                           const std::function<void(sqlite3_stmt*, std::size_t)>& bind,
                           const std::string& what, const char* first) {
  const std::string prefix = "study store " + path_ + ": cannot record " + what + ": ";
  auto fail = [&](const std::string& why) {
    // Rolls back whatever is open (a failed COMMIT leaves the transaction open); the first
    // error is the one reported.
    if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw InputError(prefix + why);
  };
  if (sqlite3_exec(db_, "BEGIN", nullptr, nullptr, nullptr) != SQLITE_OK) fail(sqlite3_errmsg(db_));
  if (first && sqlite3_exec(db_, first, nullptr, nullptr, nullptr) != SQLITE_OK)
    fail(sqlite3_errmsg(db_));
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, sql, -1, &st, nullptr) != SQLITE_OK) {
    const std::string why = sqlite3_errmsg(db_);
    sqlite3_finalize(st);
    fail(why);
  }
  for (std::size_t i = 0; i < n; ++i) {
    bind(st, i);
    if (sqlite3_step(st) != SQLITE_DONE) {
      const std::string why = sqlite3_errmsg(db_);
      sqlite3_finalize(st);
      fail(why);
    }
    sqlite3_reset(st);
  }
  sqlite3_finalize(st);
  if (sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK)
    fail(sqlite3_errmsg(db_));
}

void StudyStore::FlushLocked() {
  if (pending_.empty() || !db_ || !write_failure_.empty()) return;
  try {
    InsertAll(
        "INSERT INTO evaluations(kind, x, value) VALUES(?1, ?2, ?3)", pending_.size(),
        [&](sqlite3_stmt* st, std::size_t i) {
          const Row& r = pending_[i];
          sqlite3_bind_int(st, 1, r.kind);
          sqlite3_bind_blob(st, 2, r.x.data(), static_cast<int>(r.x.size()), SQLITE_TRANSIENT);
          sqlite3_bind_blob(st, 3, r.value.data(), static_cast<int>(r.value.size()),
                            SQLITE_TRANSIENT);
        },
        "evaluations");
  } catch (const InputError& e) {
    // The batch was rolled back; every earlier batch is committed. The evaluations are sound
    // (only their record failed), so they are not turned into failures: the run stops.
    write_failure_ = e.what();
    pending_.clear();
    if (on_write_failure_) on_write_failure_();
    return;
  }
  pending_.clear();
}

void StudyStore::SetHistory(const History& h) {
  Json columns;
  columns["parameters"] = h.parameters;
  columns["extras"] = h.extras;
  SetMeta("history_columns", columns.dump());
  std::lock_guard<std::mutex> lk(mu_);
  InsertAll(
      "INSERT INTO history(start, idx, stage, vals, eval, accepted_best, artefact, "
      "wall_seconds) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
      h.rows.size(),
      [&](sqlite3_stmt* st, std::size_t i) {
        const HistoryRow& r = h.rows[i];
        std::string vals;
        PutDoubles(vals, r.values);
        const std::string eval = EncodeEvaluation(r.eval);
        sqlite3_bind_int(st, 1, r.start);
        sqlite3_bind_int64(st, 2, r.index);
        sqlite3_bind_int(st, 3, r.stage);
        sqlite3_bind_blob(st, 4, vals.data(), static_cast<int>(vals.size()), SQLITE_TRANSIENT);
        sqlite3_bind_blob(st, 5, eval.data(), static_cast<int>(eval.size()), SQLITE_TRANSIENT);
        sqlite3_bind_int(st, 6, r.accepted_best ? 1 : 0);
        sqlite3_bind_int(st, 7, r.artefact ? 1 : 0);
        sqlite3_bind_double(st, 8, r.wall_seconds);
      },
      "the history", "DELETE FROM history");
}

StudyStore::History StudyStore::GetHistory() const {
  History h;
  if (const auto columns = GetMeta("history_columns")) {
    const Json j = Json::parse(*columns);
    h.parameters = j.at("parameters").get<std::vector<std::string>>();
    h.extras = j.at("extras").get<std::vector<std::string>>();
  }
  std::lock_guard<std::mutex> lk(mu_);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db_,
                     "SELECT start, idx, stage, vals, eval, accepted_best, artefact, wall_seconds "
                     "FROM history ORDER BY start, idx",
                     -1, &st, nullptr);
  auto blob = [st](int col) {
    const auto* b = static_cast<const char*>(sqlite3_column_blob(st, col));
    return std::string(b ? b : "", static_cast<std::size_t>(sqlite3_column_bytes(st, col)));
  };
  try {
    while (sqlite3_step(st) == SQLITE_ROW) {
      HistoryRow r;
      r.start = sqlite3_column_int(st, 0);
      r.index = static_cast<long>(sqlite3_column_int64(st, 1));
      r.stage = sqlite3_column_int(st, 2);
      const std::string vals = blob(3);
      r.values = Reader(vals).Doubles();
      r.eval = DecodeEvaluation(blob(4));
      r.accepted_best = sqlite3_column_int(st, 5) != 0;
      r.artefact = sqlite3_column_int(st, 6) != 0;
      r.wall_seconds = sqlite3_column_double(st, 7);
      h.rows.push_back(std::move(r));
    }
  } catch (...) {
    sqlite3_finalize(st);
    throw;
  }
  sqlite3_finalize(st);
  return h;
}

long StudyStore::size() const {
  std::lock_guard<std::mutex> lk(mu_);
  return static_cast<long>(cache_[0].size() + cache_[1].size());
}

void StudyStore::SetFullHook(long count) {
  std::lock_guard<std::mutex> lk(mu_);
  full_hook_count_ = count;
}

void StudyStore::SetInterruptHook(long count, int signal, bool flush_first) {
  std::lock_guard<std::mutex> lk(mu_);
  hook_count_ = count;
  hook_signal_ = signal;
  hook_flush_ = flush_first;
}

ProblemEvaluation CachedProblem::Evaluate(const std::vector<double>& x) const {
  if (auto hit = store_->FindEvaluation(x)) {
    ++hits_;
    return *hit;
  }
  ++misses_;
  ProblemEvaluation e = inner_.Evaluate(x);
  store_->AddEvaluation(x, e);
  return e;
}

std::vector<ProblemEvaluation> CachedProblem::EvaluateBatch(
    const std::vector<std::vector<double>>& xs) const {
  std::vector<ProblemEvaluation> out(xs.size());
  std::vector<std::size_t> miss;
  std::vector<std::vector<double>> miss_x;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (auto hit = store_->FindEvaluation(xs[i])) {
      ++hits_;
      out[i] = std::move(*hit);
    } else {
      miss.push_back(i);
      miss_x.push_back(xs[i]);
    }
  }
  if (miss.empty()) return out;
  misses_ += static_cast<long>(miss.size());
  std::vector<ProblemEvaluation> computed = inner_.EvaluateBatch(miss_x);
  for (std::size_t j = 0; j < miss.size(); ++j) {
    store_->AddEvaluation(miss_x[j], computed[j]);
    out[miss[j]] = std::move(computed[j]);
  }
  return out;
}

bool CachedProblem::Residuals(const std::vector<double>& x, std::vector<double>* r) const {
  bool ok = false;
  if (auto hit = store_->FindResiduals(x, &ok)) {
    ++hits_;
    *r = *hit;
    return ok;
  }
  ++misses_;
  ok = inner_.Residuals(x, r);
  store_->AddResiduals(x, ok, ok ? *r : std::vector<double>{});
  return ok;
}

}  // namespace smctune
