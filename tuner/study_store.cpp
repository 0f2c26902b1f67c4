// The study store's database: the checked statement, opening and its checks, the schema, the
// meta rows and the transactions. Its rows are in study_store_rows.cpp.

#include "tuner/study_store.hpp"

#include <sqlite3.h>

#include <cstdlib>
#include <functional>

#include "core/excerpt.hpp"
#include "core/math.hpp"
#include "tuner/study_store_detail.hpp"

namespace smctune {

using study_store_detail::CountOf;
using study_store_detail::Fnv;

StudyStatement::StudyStatement(sqlite3* db, const char* sql, std::string context)
    : db_(db), context_(std::move(context)) {
  if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) Fail();
}
StudyStatement::~StudyStatement() { sqlite3_finalize(st_); }
void StudyStatement::Text(int i, const std::string& s) {
  Check(sqlite3_bind_text(st_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT));
}
void StudyStatement::Blob(int i, const std::string& s) {
  Check(sqlite3_bind_blob(st_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT));
}
void StudyStatement::Int(int i, std::int64_t v) { Check(sqlite3_bind_int64(st_, i, v)); }
void StudyStatement::Real(int i, double v) { Check(sqlite3_bind_double(st_, i, v)); }
bool StudyStatement::Step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Fail();
}
void StudyStatement::Reset() {
  sqlite3_reset(st_);  // returns the last Step's error, already reported
  Check(sqlite3_clear_bindings(st_));
}
std::string StudyStatement::Bytes(int col) const {
  const auto* b = static_cast<const char*>(sqlite3_column_blob(st_, col));
  return std::string(b ? b : "", static_cast<std::size_t>(sqlite3_column_bytes(st_, col)));
}
std::int64_t StudyStatement::Int(int col) const { return sqlite3_column_int64(st_, col); }
double StudyStatement::Real(int col) const { return sqlite3_column_double(st_, col); }
void StudyStatement::Fail() const { throw InputError(context_ + ": " + sqlite3_errmsg(db_)); }
void StudyStatement::Check(int rc) const {
  if (rc != SQLITE_OK) Fail();
}

long study_store_detail::CountOf(const std::optional<std::string>& text,
                                 const std::string& damaged) {
  if (!text) return 0;
  char* end = nullptr;
  const long n = std::strtol(text->c_str(), &end, 10);
  if (text->empty() || *end != '\0' || n < 0)
    throw InputError(damaged + "row count " + Excerpt(*text) + " is not a count");
  return n;
}

namespace {

// Ranks of an MPI run open the store together (cli/mpi.hpp): a writer waits this long for
// another connection's lock instead of failing with "database is locked".
constexpr int kBusyTimeoutMs = 30000;
constexpr const char* kSchema = "2";

std::int64_t MetaSum(const std::string& key, const std::string& value) {
  return Fnv().Field(key).Field(value).value();
}

// The database at path, opened (created if needed) for reading and writing.
sqlite3* OpenDatabase(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string why = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw InputError("cannot open study store " + path + ": " + why);
  }
  return db;
}

// The pages themselves (b-trees, free list, record formats); the rows are checked apart.
void CheckPages(sqlite3* db, const std::string& path, const std::string& damaged) {
  StudyStatement q(db, "PRAGMA quick_check", "study store " + path + ": integrity check");
  if (q.Step()) {
    const std::string result = q.Bytes(0);
    if (result != "ok") throw InputError(damaged + Excerpt(result));
  }
}

// A store of schema 1 (before row checksums) is refused, not trusted.
void RefuseSchema1(sqlite3* db, const std::string& path) {
  StudyStatement t(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'",
                   "study store " + path);
  if (t.Step() && t.Int(0) > 0) {
    StudyStatement c(db, "SELECT count(*) FROM pragma_table_info('meta') WHERE name = 'checksum'",
                     "study store " + path);
    if (c.Step() && c.Int(0) == 0)
      throw InputError("study store " + path +
                       " has schema 1 (no row checksums; written by an older smctune), "
                       "expected " +
                       kSchema + ": start a new study");
  }
}

}  // namespace

StudyStore::StudyStore(const std::string& path) : path_(path) {
  db_ = OpenDatabase(path);
  try {
    if (sqlite3_busy_timeout(db_, kBusyTimeoutMs) != SQLITE_OK)
      throw InputError("study store " + path + ": " + sqlite3_errmsg(db_));
    // WAL: readers never block the writer and a crash leaves every committed batch intact;
    // synchronous=NORMAL keeps WAL's durability for committed transactions on process death.
    Exec("PRAGMA journal_mode=WAL");
    Exec("PRAGMA synchronous=NORMAL");
    const std::string damaged = "study store " + path + " is damaged: ";
    CheckPages(db_, path, damaged);
    RefuseSchema1(db_, path);
    Exec(
        "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL, "
        "checksum INTEGER NOT NULL)");
    Exec(
        "CREATE TABLE IF NOT EXISTS evaluations(id INTEGER PRIMARY KEY, kind INTEGER NOT NULL, "
        "x BLOB NOT NULL, value BLOB NOT NULL, checksum INTEGER NOT NULL)");
    Exec(
        "CREATE TABLE IF NOT EXISTS history(start INTEGER NOT NULL, idx INTEGER NOT NULL, "
        "stage INTEGER NOT NULL, vals BLOB NOT NULL, eval BLOB NOT NULL, "
        "accepted_best INTEGER NOT NULL, artefact INTEGER NOT NULL, wall_seconds REAL NOT NULL, "
        "checksum INTEGER NOT NULL, PRIMARY KEY(start, idx))");
    const auto schema = GetMeta("schema");
    if (schema && *schema != kSchema)
      throw InputError("study store " + path + " has schema " + Excerpt(*schema) + ", expected " +
                       kSchema);
    if (!schema) SetMeta("schema", kSchema);
    loaded_ = study_store_detail::LoadEvaluations(db_, path, damaged, cache_);
    // Rows that vanished whole (a damaged page, a lost WAL frame) are told by the count that
    // each batch writes with its rows.
    const long recorded = CountOf(GetMeta("evaluations"), damaged);
    if (recorded != loaded_)
      throw InputError(damaged + "it holds " + std::to_string(loaded_) +
                       " evaluation rows, its record says " + std::to_string(recorded));
    stored_ = loaded_;
    ReadHistory(nullptr);  // checks the history's rows too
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
    const std::string why = msg ? msg : sqlite3_errmsg(db_);
    sqlite3_free(msg);
    throw InputError("study store " + path_ + ": " + why);
  }
}

void StudyStore::Checkpoint() {
  // PASSIVE copies every frame when no other connection reads; a lost -wal then loses at most
  // the batch written since.
  if (sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr) !=
      SQLITE_OK)
    throw InputError("study store " + path_ + ": cannot checkpoint: " + sqlite3_errmsg(db_));
}

std::optional<std::string> StudyStore::GetMeta(const std::string& key) const {
  std::lock_guard<std::mutex> lk(mu_);
  return GetMetaLocked(key);
}

std::optional<std::string> StudyStore::GetMetaLocked(const std::string& key) const {
  StudyStatement st(db_, "SELECT key, value, checksum FROM meta WHERE key = ?1",
                    "study store " + path_ + ": cannot read " + key);
  st.Text(1, key);
  if (!st.Step()) return std::nullopt;
  std::string value = st.Bytes(1);
  if (st.Bytes(0) != key || st.Int(2) != MetaSum(key, value))
    throw InputError("study store " + path_ + " is damaged: meta row " + key +
                     " fails its checksum");
  return value;
}

void StudyStore::PutMetaLocked(const std::string& key, const std::string& value) {
  StudyStatement st(db_, "INSERT OR REPLACE INTO meta(key, value, checksum) VALUES(?1, ?2, ?3)",
                    "study store " + path_ + ": cannot write " + key);
  st.Text(1, key);
  st.Text(2, value);
  st.Int(3, MetaSum(key, value));
  st.Step();
}

void StudyStore::SetMeta(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lk(mu_);
  PutMetaLocked(key, value);
  Checkpoint();
}

void StudyStore::InsertAll(const char* sql, std::size_t n,
                           const std::function<void(StudyStatement&, std::size_t)>& bind,
                           const std::string& what, const char* first,
                           const std::function<void()>& also) {
  const std::string context = "study store " + path_ + ": cannot record " + what;
  try {
    StudyStatement begin(db_, "BEGIN", context);
    begin.Step();
    if (first) StudyStatement(db_, first, context).Step();
    StudyStatement st(db_, sql, context);
    for (std::size_t i = 0; i < n; ++i) {
      bind(st, i);
      st.Step();
      st.Reset();
    }
    if (also) also();
    StudyStatement(db_, "COMMIT", context).Step();
    Checkpoint();
  } catch (const InputError& e) {
    // Rolls back whatever is open (a failed COMMIT leaves the transaction open).
    if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    const std::string why = e.what();
    // One prefix: a message from the statements above already carries the context.
    throw InputError(why.rfind(context, 0) == 0 ? why : context + ": " + why);
  }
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

}  // namespace smctune
