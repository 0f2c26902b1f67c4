// The study store's history table: history.csv is its export, so the rows must come back from
// SQLite bit for bit (doubles as IEEE bytes or REAL, failures as text) and the exported CSV be
// byte-identical to the CSV of the rows the run held in memory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/math.hpp"
#include "temp_dir.hpp"
#include "tuner/study_store.hpp"
#include "tuner/tune_report.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;

StudyStore::History SampleHistory() {
  StudyStore::History h;
  h.parameters = {"k3", "observer.R"};
  h.extras = {"paper-4.1.iae", "paper-4.1.effort"};
  const double inf = std::numeric_limits<double>::infinity();
  auto row = [](int start, int stage, long index, std::vector<double> v, bool ok, double cost,
                std::vector<double> g, std::vector<double> extras, std::string failure, bool best,
                bool artefact, double wall) {
    HistoryRow r;
    r.start = start;
    r.stage = stage;
    r.index = index;
    r.values = std::move(v);
    r.eval.ok = ok;
    r.eval.cost = cost;
    r.eval.constraints = std::move(g);
    r.eval.extras = std::move(extras);
    r.eval.failure = std::move(failure);
    r.accepted_best = best;
    r.artefact = artefact;
    r.wall_seconds = wall;
    return r;
  };
  // Inserted out of order: the table is read back ordered by (start, index).
  h.rows.push_back(row(1, 0, 0, {12.5, 0.1 + 0.2}, true, 1.0000000000000002, {-1e-7, 2e-6},
                       {0.004983, 53.61}, "", true, false, 0.0125));
  h.rows.push_back(row(0, 0, 0, {100.0, 50.0}, true, 2.0, {-0.5}, {0.00498312, 53.6149}, "", true,
                       false, 0.001));
  h.rows.push_back(row(0, 1, 1, {1e-300, 5e-324}, false, std::nan(""), {}, {inf, -inf}, "diverged",
                       false, false, 0.002));
  h.rows.push_back(
      row(0, 1, 2, {-0.0, 1.7976931348623157e308}, true, 0.5, {0.0}, {}, "", false, true, 0.003));
  h.rows.push_back(row(0, 1, 3, {3.0}, true, 0.25, {}, {1.0}, "", false, false, 12345.678));
  return h;
}

TEST(StudyStoreHistory, ExportIsByteIdenticalToTheRowsTheRunHeld) {
  const test_util::TempDir tmp("smctune_store_");
  const std::filesystem::path& dir = tmp.path();
  const StudyStore::History h = SampleHistory();
  StudyStore::History sorted = h;
  std::stable_sort(sorted.rows.begin(), sorted.rows.end(), [](const auto& a, const auto& b) {
    return a.start != b.start ? a.start < b.start : a.index < b.index;
  });
  const std::string expected = HistoryCsv(sorted);
  {
    StudyStore store((dir / "study.db").string());
    store.SetHistory(h);
    EXPECT_EQ(HistoryCsv(store.GetHistory()), expected);
  }
  // Reopened (what --resume and any reader see), and replaced whole by a later SetHistory.
  StudyStore store((dir / "study.db").string());
  const StudyStore::History back = store.GetHistory();
  EXPECT_EQ(back.parameters, h.parameters);
  EXPECT_EQ(back.extras, h.extras);
  ASSERT_EQ(back.rows.size(), h.rows.size());
  EXPECT_EQ(HistoryCsv(back), expected);
  // Bit for bit, including -0, the smallest subnormal and the largest double.
  // back is ordered (0,0), (0,1), (0,2), (0,3), (1,0).
  EXPECT_EQ(back.rows[4].start, 1);
  EXPECT_TRUE(std::signbit(back.rows[2].values[0]));
  EXPECT_EQ(back.rows[1].values[1], 5e-324);
  EXPECT_EQ(back.rows[2].values[1], 1.7976931348623157e308);
  EXPECT_TRUE(std::isnan(back.rows[1].eval.cost));
  EXPECT_EQ(back.rows[1].eval.failure, "diverged");
  EXPECT_EQ(back.rows[4].eval.constraints, h.rows[0].eval.constraints);
  EXPECT_EQ(back.rows[3].wall_seconds, 12345.678);
  // The CSV shows what HistoryCsv promises: %.17g, non-finite values empty, failure text.
  EXPECT_NE(expected.find("\n0,1,1,1e-300,4.9406564584124654e-324,,0,diverged,"
                          ",,0,0,0.002\n"),
            std::string::npos)
      << expected;
  StudyStore::History shorter = h;
  shorter.rows.resize(1);
  store.SetHistory(shorter);
  EXPECT_EQ(store.GetHistory().rows.size(), 1u);
}

TEST(StudyStoreHistory, AStoreWithoutHistoryExportsTheHeaderOnly) {
  const test_util::TempDir tmp("smctune_store_empty_");
  const std::filesystem::path& dir = tmp.path();
  StudyStore store((dir / "study.db").string());
  EXPECT_EQ(HistoryCsv(store.GetHistory()),
            "start,stage,index,cost,feasible,outcome,accepted_best,artefact,wall_seconds\n");
}

// A full disk (the hook caps the database at its size, so SQLite itself answers "database or
// disk is full"): the evaluation being recorded is sound, so recording it never throws into the
// candidate; the failure is kept, reported once, and every batch committed before it stays.
TEST(StudyStoreWrites, AFailedWriteStopsRecordingAndKeepsTheCommittedBatches) {
  const test_util::TempDir tmp("smctune_store_full_");
  const std::filesystem::path& dir = tmp.path();
  const std::string db = (dir / "study.db").string();
  auto eval = [](int i) {
    ProblemEvaluation e;
    e.ok = true;
    e.cost = 0.5 + i;
    e.constraints = {-1.0 * i};
    e.extras.assign(12, 0.25 * i);
    return e;
  };
  auto point = [](int i) { return std::vector<double>{0.001 * i, 0.5, 0.25, 1.0 / (i + 1)}; };
  int calls = 0;
  {
    StudyStore store(db);
    store.set_batch_rows(4);
    store.SetOnWriteFailure([&calls] { ++calls; });
    store.SetFullHook(8);
    for (int i = 0; i < 400; ++i) EXPECT_NO_THROW(store.AddEvaluation(point(i), eval(i)));
    ASSERT_TRUE(store.write_failure().has_value());
    EXPECT_EQ(*store.write_failure(),
              "study store " + db + ": cannot record evaluations: database or disk is full");
    EXPECT_EQ(calls, 1);
    try {
      store.Flush();
      ADD_FAILURE() << "Flush after a failed write did not throw";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), *store.write_failure());
    }
  }
  const StudyStore back(db);
  EXPECT_GE(back.loaded(), 8);
  EXPECT_LT(back.loaded(), 400);
  EXPECT_EQ(back.loaded() % 4, 0);  // whole batches, the failed one rolled back
  for (int i = 0; i < back.loaded(); ++i) {
    const auto e = back.FindEvaluation(point(i));
    ASSERT_TRUE(e.has_value()) << i;
    EXPECT_EQ(e->cost, eval(i).cost);
  }
  EXPECT_FALSE(back.FindEvaluation(point(static_cast<int>(back.loaded()))).has_value());
}

// ---- damage: nothing damaged is replayed -------------------------------------------------------

class StudyStoreDamage : public test_util::TempDirTest {
 protected:
  StudyStoreDamage() : TempDirTest("smctune_store_damage_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    db_ = (tmp_ / "study.db").string();
  }
  static ProblemEvaluation Eval(int i) {
    ProblemEvaluation e;
    e.ok = true;
    e.cost = 1234.5678 + i;  // a value whose bytes can be found in the file
    e.constraints = {-0.5};
    e.extras = {0.125 * i};
    return e;
  }
  static std::vector<double> Point(int i) { return {0.01 * i, 0.75}; }
  /// A closed store (WAL checkpointed into study.db) with n evaluations and a history.
  void Fill(int n) {
    StudyStore store(db_);
    store.SetMeta("command", "[\"tune\"]");
    for (int i = 0; i < n; ++i) store.AddEvaluation(Point(i), Eval(i));
    store.Flush();
    store.SetHistory(SampleHistory());
  }
  /// Runs sql on the store's file directly (what a damaged disk or another program does).
  void Sql(const std::string& sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(db_.c_str(), &db), SQLITE_OK);
    char* msg = nullptr;
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg), SQLITE_OK) << msg;
    sqlite3_free(msg);
    sqlite3_close(db);
  }
  /// The message of the InputError that opening the store throws ("" if it opens).
  std::string OpenError() {
    try {
      StudyStore store(db_);
      store.GetHistory();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string db_;
};

TEST_F(StudyStoreDamage, AFlippedBitInAStoredValueIsRefusedNamingTheRow) {
  Fill(40);
  std::string bytes;
  {
    std::ifstream in(db_, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const double cost = Eval(17).cost;
  std::string needle(sizeof cost, '\0');
  std::memcpy(needle.data(), &cost, sizeof cost);
  const auto at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 2] = static_cast<char>(bytes[at + 2] ^ 0x10);  // a mantissa bit of row 18's cost
  std::ofstream(db_, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_EQ(OpenError(),
            "study store " + db_ + " is damaged: evaluation row 18 fails its checksum");
}

TEST_F(StudyStoreDamage, ChangedOrVanishedRowsAreRefused) {
  struct Case {
    const char* sql;
    std::string error;
  };
  const std::string damaged = " is damaged: ";
  for (const Case& c : {
           Case{"UPDATE evaluations SET value = substr(value, 1, 8) || x'00' || "
                "substr(value, 10) WHERE id = 5",
                damaged + "evaluation row 5 fails its checksum"},
           Case{"UPDATE evaluations SET kind = 1 WHERE id = 7",
                damaged + "evaluation row 7 fails its checksum"},
           Case{"DELETE FROM evaluations WHERE id = 30",
                damaged + "it holds 39 evaluation rows, its record says 40"},
           Case{"UPDATE history SET wall_seconds = 1.5 WHERE start = 0 AND idx = 2",
                damaged + "history row (start 0, index 2) fails its checksum"},
           Case{"DELETE FROM history WHERE start = 1",
                damaged + "it holds 4 history rows, its record says 5"},
           Case{"UPDATE meta SET value = '[\"tune\",\"--budget\",\"9\"]' WHERE key = 'command'",
                damaged + "meta row command fails its checksum"},
           Case{"UPDATE meta SET value = '40x' WHERE key = 'evaluations'",
                damaged + "meta row evaluations fails its checksum"},
       }) {
    SCOPED_TRACE(c.sql);
    fs::remove(db_);
    Fill(40);
    ASSERT_EQ(OpenError(), "");
    Sql(c.sql);
    if (std::string(c.sql).find("command") != std::string::npos) {
      StudyStore store(db_);  // the meta rows are checked as they are read
      EXPECT_THROW(
          {
            try {
              store.GetMeta("command");
            } catch (const InputError& e) {
              EXPECT_EQ(std::string(e.what()), "study store " + db_ + c.error);
              throw;
            }
          },
          InputError);
    } else {
      EXPECT_EQ(OpenError(), "study store " + db_ + c.error);
    }
  }
}

TEST_F(StudyStoreDamage, AStoreWithoutChecksumsIsRefused) {
  Sql("CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
      "INSERT INTO meta VALUES('schema', '1');"
      "CREATE TABLE evaluations(id INTEGER PRIMARY KEY, kind INTEGER NOT NULL, x BLOB NOT NULL, "
      "value BLOB NOT NULL)");
  EXPECT_EQ(OpenError(), "study store " + db_ +
                             " has schema 1 (no row checksums; written by an older smctune), "
                             "expected 2: start a new study");
}

TEST_F(StudyStoreDamage, DamagedPagesAreRefusedByTheIntegrityCheck) {
  Fill(400);  // several pages of evaluations
  std::string bytes;
  {
    std::ifstream in(db_, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 4 * 4096u);
  // The cell-pointer area of the third page: rows point elsewhere.
  for (std::size_t i = 2 * 4096 + 8; i < 2 * 4096 + 40; ++i) bytes[i] = static_cast<char>(0xA5);
  std::ofstream(db_, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_THAT(OpenError(), ::testing::StartsWith("study store " + db_));
}

// A killed run whose -wal file is then lost keeps every batch but the one in flight: each batch
// is checkpointed into study.db as it is written.
TEST_F(StudyStoreDamage, ALostWalLosesAtMostTheBatchInFlight) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto* store = new StudyStore(db_);  // never closed: the process dies with the WAL open
    store->SetMeta("command", "[\"tune\"]");
    for (int i = 0; i < 40; ++i) store->AddEvaluation(Point(i), Eval(i));  // 2 batches + 8
    std::_Exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(fs::exists(db_ + "-wal"));
  fs::remove(db_ + "-wal");
  fs::remove(db_ + "-shm");
  const StudyStore store(db_);
  EXPECT_EQ(store.GetMeta("command").value_or(""), "[\"tune\"]");
  EXPECT_GE(store.loaded(), 16);  // 32 were written, 8 were pending
  for (int i = 0; i < store.loaded(); ++i) EXPECT_TRUE(store.FindEvaluation(Point(i))) << i;
}

}  // namespace
}  // namespace smctune
