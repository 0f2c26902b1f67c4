// The study store's rows: the value encoding, the evaluations (cache, batches) and the history.

#include <csignal>
#include <cstring>
#include <functional>

#include "core/math.hpp"
#include "results/json_io.hpp"
#include "tuner/study_store.hpp"
#include "tuner/study_store_detail.hpp"

namespace smctune {

using study_store_detail::CountOf;
using study_store_detail::Fnv;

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

// ---- row checksums (study_store_detail.hpp's Fnv) ------------------------------------------

std::int64_t EvaluationSum(std::int64_t kind, const std::string& x, const std::string& value) {
  return Fnv().Int(kind).Field(x).Field(value).value();
}

// The raw fields of a history row, as stored.
struct HistoryFields {
  std::int64_t start = 0, idx = 0, stage = 0, accepted_best = 0, artefact = 0;
  std::string vals, eval;
  double wall_seconds = 0.0;
  std::int64_t Sum() const {
    return Fnv()
        .Int(start)
        .Int(idx)
        .Int(stage)
        .Field(vals)
        .Field(eval)
        .Int(accepted_best)
        .Int(artefact)
        .Real(wall_seconds)
        .value();
  }
};

}  // namespace

long study_store_detail::LoadEvaluations(sqlite3* db, const std::string& path,
                                         const std::string& damaged,
                                         std::unordered_map<std::string, std::string>* cache) {
  StudyStatement st(db, "SELECT id, kind, x, value, checksum FROM evaluations ORDER BY id",
                    "study store " + path + ": cannot read the evaluations");
  long loaded = 0;
  while (st.Step()) {
    const std::int64_t kind = st.Int(1);
    std::string x = st.Bytes(2), v = st.Bytes(3);
    if ((kind != 0 && kind != 1) || st.Int(4) != EvaluationSum(kind, x, v))
      throw InputError(damaged + "evaluation row " + std::to_string(st.Int(0)) +
                       " fails its checksum");
    cache[kind].emplace(std::move(x), std::move(v));
    ++loaded;
  }
  return loaded;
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
      StudyStatement st(db_, "PRAGMA page_count", "study store " + path_);
      const std::int64_t pages = st.Step() ? st.Int(0) : 0;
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

void StudyStore::FlushLocked() {
  if (pending_.empty() || !db_ || !write_failure_.empty()) return;
  try {
    InsertAll(
        "INSERT INTO evaluations(kind, x, value, checksum) VALUES(?1, ?2, ?3, ?4)", pending_.size(),
        [&](StudyStatement& st, std::size_t i) {
          const Row& r = pending_[i];
          st.Int(1, r.kind);
          st.Blob(2, r.x);
          st.Blob(3, r.value);
          st.Int(4, EvaluationSum(r.kind, r.x, r.value));
        },
        "evaluations", nullptr,
        [&] {
          PutMetaLocked("evaluations",
                        std::to_string(stored_ + static_cast<long>(pending_.size())));
        });
  } catch (const InputError& e) {
    // The batch was rolled back; every earlier batch is committed. The evaluations are sound
    // (only their record failed), so they are not turned into failures: the run stops.
    write_failure_ = e.what();
    pending_.clear();
    if (on_write_failure_) on_write_failure_();
    return;
  }
  stored_ += static_cast<long>(pending_.size());
  pending_.clear();
}

void StudyStore::SetHistory(const History& h) {
  Json columns;
  columns["parameters"] = h.parameters;
  columns["extras"] = h.extras;
  std::lock_guard<std::mutex> lk(mu_);
  InsertAll(
      "INSERT INTO history(start, idx, stage, vals, eval, accepted_best, artefact, "
      "wall_seconds, checksum) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
      h.rows.size(),
      [&](StudyStatement& st, std::size_t i) {
        const HistoryRow& r = h.rows[i];
        HistoryFields f;
        f.start = r.start;
        f.idx = r.index;
        f.stage = r.stage;
        PutDoubles(f.vals, r.values);
        f.eval = EncodeEvaluation(r.eval);
        f.accepted_best = r.accepted_best ? 1 : 0;
        f.artefact = r.artefact ? 1 : 0;
        f.wall_seconds = r.wall_seconds;
        st.Int(1, f.start);
        st.Int(2, f.idx);
        st.Int(3, f.stage);
        st.Blob(4, f.vals);
        st.Blob(5, f.eval);
        st.Int(6, f.accepted_best);
        st.Int(7, f.artefact);
        st.Real(8, f.wall_seconds);
        st.Int(9, f.Sum());
      },
      "the history", "DELETE FROM history",
      [&] {
        PutMetaLocked("history_columns", columns.dump());
        PutMetaLocked("history_rows", std::to_string(h.rows.size()));
      });
}

void StudyStore::ReadHistory(History* h) const {
  const std::string damaged = "study store " + path_ + " is damaged: ";
  StudyStatement st(db_,
                    "SELECT start, idx, stage, vals, eval, accepted_best, artefact, wall_seconds, "
                    "checksum FROM history ORDER BY start, idx",
                    "study store " + path_ + ": cannot read the history");
  long n = 0;
  while (st.Step()) {
    HistoryFields f;
    f.start = st.Int(0);
    f.idx = st.Int(1);
    f.stage = st.Int(2);
    f.vals = st.Bytes(3);
    f.eval = st.Bytes(4);
    f.accepted_best = st.Int(5);
    f.artefact = st.Int(6);
    f.wall_seconds = st.Real(7);
    if (st.Int(8) != f.Sum())
      throw InputError(damaged + "history row (start " + std::to_string(f.start) + ", index " +
                       std::to_string(f.idx) + ") fails its checksum");
    ++n;
    if (!h) continue;
    HistoryRow r;
    r.start = static_cast<int>(f.start);
    r.index = static_cast<long>(f.idx);
    r.stage = static_cast<int>(f.stage);
    r.values = Reader(f.vals).Doubles();
    r.eval = DecodeEvaluation(f.eval);
    r.accepted_best = f.accepted_best != 0;
    r.artefact = f.artefact != 0;
    r.wall_seconds = f.wall_seconds;
    h->rows.push_back(std::move(r));
  }
  const long recorded = CountOf(GetMetaLocked("history_rows"), damaged);
  if (recorded != n)
    throw InputError(damaged + "it holds " + std::to_string(n) + " history rows, its record says " +
                     std::to_string(recorded));
}

StudyStore::History StudyStore::GetHistory() const {
  History h;
  if (const auto columns = GetMeta("history_columns")) {
    const Json j = Json::parse(*columns);
    h.parameters = j.at("parameters").get<std::vector<std::string>>();
    h.extras = j.at("extras").get<std::vector<std::string>>();
  }
  std::lock_guard<std::mutex> lk(mu_);
  ReadHistory(&h);
  return h;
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
