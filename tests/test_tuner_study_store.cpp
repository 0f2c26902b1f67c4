// The study store's history table: history.csv is its export, so the rows must come back from
// SQLite bit for bit (doubles as IEEE bytes or REAL, failures as text) and the exported CSV be
// byte-identical to the CSV of the rows the run held in memory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/math.hpp"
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
  const fs::path dir = fs::temp_directory_path() / ("smctune_store_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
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
  fs::remove_all(dir);
}

TEST(StudyStoreHistory, AStoreWithoutHistoryExportsTheHeaderOnly) {
  const fs::path dir =
      fs::temp_directory_path() / ("smctune_store_empty_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  StudyStore store((dir / "study.db").string());
  EXPECT_EQ(HistoryCsv(store.GetHistory()),
            "start,stage,index,cost,feasible,outcome,accepted_best,artefact,wall_seconds\n");
  fs::remove_all(dir);
}

// A full disk (the hook caps the database at its size, so SQLite itself answers "database or
// disk is full"): the evaluation being recorded is sound, so recording it never throws into the
// candidate; the failure is kept, reported once, and every batch committed before it stays.
TEST(StudyStoreWrites, AFailedWriteStopsRecordingAndKeepsTheCommittedBatches) {
  const fs::path dir =
      fs::temp_directory_path() / ("smctune_store_full_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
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
  fs::remove_all(dir);
}

}  // namespace
}  // namespace smctune
