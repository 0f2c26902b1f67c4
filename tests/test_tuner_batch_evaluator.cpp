// Tests of the batch evaluators (tuner/batch_evaluator.hpp): every index runs exactly once and
// its result lands in its own slot for every implementation, schedule and thread count.

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/math.hpp"
#include "tuner/batch_evaluator.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

TEST(BatchEvaluator, EveryImplementationRunsEachIndexOnceAndCollectsByIndex) {
  std::vector<std::unique_ptr<BatchEvaluator>> evs;
  evs.push_back(std::make_unique<SerialBatchEvaluator>());
  evs.push_back(std::make_unique<SerialBatchEvaluator>(4));
  for (int t : {1, 2, 3, 7})
    for (auto sched :
         {ThreadBatchOptions::Schedule::kStatic, ThreadBatchOptions::Schedule::kDynamic})
      for (int chunk : {1, 3})
        for (int lanes : {1, 4}) {
          ThreadBatchOptions o;
          o.threads = t;
          o.schedule = sched;
          o.chunk = chunk;
          o.lanes = lanes;
          evs.push_back(std::make_unique<ThreadBatchEvaluator>(o));
        }
  for (std::size_t n : {0u, 1u, 2u, 5u, 64u, 101u}) {
    for (const auto& ev : evs) {
      SCOPED_TRACE(ev->name() + " n=" + std::to_string(n));
      std::vector<std::atomic<int>> visits(n);
      std::vector<double> out(n, -1.0);
      ev->Run(n, [&](std::size_t b, std::size_t e) {
        ASSERT_LT(b, e);
        ASSERT_LE(e, n);
        // Lock-step callables get whole lane groups: ranges start on a multiple of lanes()
        // and only the last one is shorter than a multiple of it.
        const std::size_t L = static_cast<std::size_t>(ev->lanes());
        EXPECT_EQ(b % L, 0u);
        if (e < n) EXPECT_EQ((e - b) % L, 0u);
        for (std::size_t i = b; i < e; ++i) {
          ++visits[i];
          out[i] = std::sin(static_cast<double>(i));
        }
      });
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(visits[i].load(), 1) << i;
        EXPECT_EQ(Bits(out[i]), Bits(std::sin(static_cast<double>(i)))) << i;
      }
    }
  }
}

TEST(BatchEvaluator, ThreadsReallyRunConcurrently) {
  // Two items that each wait, inside their work, for the other to be inside its own: only when
  // both ranges run at one moment does either see two inside (one after the other, each sees
  // only itself and gives up).
  ThreadBatchOptions o;
  o.threads = 2;
  o.schedule = ThreadBatchOptions::Schedule::kStatic;
  const ThreadBatchEvaluator ev(o);
  std::atomic<int> inside{0};
  std::atomic<bool> both{false};
  ev.Run(2, [&](std::size_t, std::size_t) {
    ++inside;
    for (int i = 0; i < 2000000 && inside.load() < 2; ++i) std::this_thread::yield();
    if (inside.load() == 2) both = true;
    --inside;
  });
  EXPECT_TRUE(both.load());
}

TEST(BatchEvaluator, RethrowsTheLowestRangeExceptionAfterEveryItemRan) {
  ThreadBatchOptions o;
  o.threads = 3;
  const ThreadBatchEvaluator ev(o);
  std::atomic<int> ran{0};
  try {
    ev.Run(10, [&](std::size_t b, std::size_t) {
      ++ran;
      if (b == 7 || b == 4) throw std::runtime_error("item " + std::to_string(b));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 4");
  }
  EXPECT_EQ(ran.load(), 10);
}

TEST(BatchEvaluator, InvalidOptionsNameTheField) {
  ThreadBatchOptions o;
  o.threads = 0;
  try {
    ThreadBatchEvaluator ev(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("threads"));
    EXPECT_THAT(e.what(), HasSubstr(">= 1"));
  }
  o.threads = 2;
  o.chunk = -1;
  EXPECT_THROW(ThreadBatchEvaluator{o}, InputError);
  EXPECT_EQ(MakeBatchEvaluator(1)->name(), "serial");
  EXPECT_EQ(MakeBatchEvaluator(4)->concurrency(), 4);
  EXPECT_EQ(MakeBatchEvaluator(1, 8)->name(), "serial+lanes:8");
  EXPECT_EQ(MakeBatchEvaluator(2, 4)->name(), "threads:2:dynamic+lanes:4");
  EXPECT_EQ(MakeBatchEvaluator(2, 4)->lanes(), 4);
  for (int bad : {0, -3, kMaxLanesPerRange + 1}) {
    o.chunk = 1;
    o.lanes = bad;
    try {
      ThreadBatchEvaluator ev(o);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("lanes = " + std::to_string(bad)));
      EXPECT_THAT(e.what(), HasSubstr("1 <= lanes <= 64"));
    }
    EXPECT_THROW(SerialBatchEvaluator{bad}, InputError);
  }
}

// The serialised form: a range callable's results land by index, a per-item callable is
// adapted by PerItem, and a range that returns the wrong count is an error, not a silent gap.
TEST(BatchEvaluator, SerialisedRangesLandByIndex) {
  const auto range = [](const std::string& p, std::size_t b, std::size_t e) {
    std::vector<std::string> out;
    for (std::size_t i = b; i < e; ++i) out.push_back(p + std::to_string(i));
    return out;
  };
  for (const auto& ev :
       {MakeBatchEvaluator(1), MakeBatchEvaluator(3, 2), MakeBatchEvaluator(1, 4)}) {
    const std::vector<std::string> got = ev->RunSerialised(7, "x", range);
    EXPECT_EQ(got, (std::vector<std::string>{"x0", "x1", "x2", "x3", "x4", "x5", "x6"}))
        << ev->name();
    const BatchEvaluator::SerialItemFn item = [](const std::string& p, std::size_t i) {
      return p + "-" + std::to_string(i);
    };
    EXPECT_EQ(ev->RunSerialised(3, "y", item), (std::vector<std::string>{"y-0", "y-1", "y-2"}));
    const auto short_range = [](const std::string&, std::size_t, std::size_t) {
      return std::vector<std::string>{};
    };
    EXPECT_THROW(ev->RunSerialised(4, "", short_range), std::logic_error) << ev->name();
  }
}

}  // namespace
}  // namespace smctune
