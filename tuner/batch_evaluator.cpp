#include "tuner/batch_evaluator.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <thread>

#include "core/math.hpp"

namespace smctune {

namespace {

std::string LanesSuffix(int lanes) { return lanes > 1 ? "+lanes:" + std::to_string(lanes) : ""; }

bool LanesValid(int lanes, std::string* error) {
  if (lanes < 1 || lanes > kMaxLanesPerRange)
    return Fail(error, "lanes", lanes, "1 <= lanes <= " + std::to_string(kMaxLanesPerRange));
  return true;
}

}  // namespace

BatchEvaluator::SerialRangeFn PerItem(BatchEvaluator::SerialItemFn item) {
  return [item = std::move(item)](const std::string& payload, std::size_t begin, std::size_t end) {
    std::vector<std::string> out;
    out.reserve(end - begin);
    for (std::size_t i = begin; i < end; ++i) out.push_back(item(payload, i));
    return out;
  };
}

SerialBatchEvaluator::SerialBatchEvaluator(int lanes) : lanes_(lanes) {
  std::string err;
  if (!LanesValid(lanes, &err)) throw InputError("serial batch evaluator: " + err);
}

std::string SerialBatchEvaluator::name() const { return "serial" + LanesSuffix(lanes_); }

void SerialBatchEvaluator::Run(std::size_t n, const RangeFn& range) const {
  if (n > 0) range(0, n);
}

bool ThreadBatchOptions::IsValid(std::string* error) const {
  if (threads < 1) return Fail(error, "threads", threads, "threads >= 1");
  if (chunk < 1) return Fail(error, "chunk", chunk, "chunk >= 1");
  return LanesValid(lanes, error);
}

ThreadBatchEvaluator::ThreadBatchEvaluator(ThreadBatchOptions options) : options_(options) {
  std::string err;
  if (!options_.IsValid(&err)) throw InputError("thread batch evaluator: " + err);
}

std::string ThreadBatchEvaluator::name() const {
  const bool dynamic = options_.schedule == ThreadBatchOptions::Schedule::kDynamic;
  return "threads:" + std::to_string(options_.threads) + (dynamic ? ":dynamic" : ":static") +
         LanesSuffix(options_.lanes);
}

void ThreadBatchEvaluator::Run(std::size_t n, const RangeFn& range) const {
  if (n == 0) return;
  const bool dynamic = options_.schedule == ThreadBatchOptions::Schedule::kDynamic;
  // Ranges are whole multiples of the lane count, so lock-step callables fill their lanes.
  const std::size_t L = static_cast<std::size_t>(options_.lanes);
  const std::size_t T = static_cast<std::size_t>(options_.threads);
  const std::size_t chunk =
      dynamic ? static_cast<std::size_t>(options_.chunk) * L : ((n + L - 1) / L + T - 1) / T * L;
  const std::size_t ranges = (n + chunk - 1) / chunk;
  const std::size_t workers =
      std::min<std::size_t>(static_cast<std::size_t>(options_.threads), ranges);
  // One exception slot per range, so the rethrown one does not depend on timing.
  std::vector<std::exception_ptr> errors(ranges);
  std::atomic<std::size_t> next{0};
  auto run_range = [&](std::size_t r) {
    const std::size_t begin = r * chunk;
    try {
      range(begin, std::min(n, begin + chunk));
    } catch (...) {
      errors[r] = std::current_exception();
    }
  };
  auto worker = [&](std::size_t w) {
    if (!dynamic) {
      if (w < ranges) run_range(w);  // static: range w belongs to thread w
      return;
    }
    for (std::size_t r = next.fetch_add(1); r < ranges; r = next.fetch_add(1)) run_range(r);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(worker, w);
  worker(0);
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

std::vector<std::string> BatchEvaluator::RunSerialised(std::size_t n, const std::string& payload,
                                                       const SerialRangeFn& range) const {
  std::vector<std::string> out(n);
  Run(n, [&](std::size_t begin, std::size_t end) {
    std::vector<std::string> got = range(payload, begin, end);
    if (got.size() != end - begin)
      throw std::logic_error("a serialised range returned " + std::to_string(got.size()) +
                             " results for " + std::to_string(end - begin) + " items");
    std::move(got.begin(), got.end(), out.begin() + static_cast<std::ptrdiff_t>(begin));
  });
  return out;
}

std::vector<std::string> BatchEvaluator::RunSerialised(std::size_t n, const std::string& payload,
                                                       const SerialItemFn& item) const {
  return RunSerialised(n, payload, PerItem(item));
}

namespace {

template <class T>
void Put(std::string* s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s->append(b, sizeof(T));
}

template <class T>
T Take(const std::string& s, std::size_t* at) {
  if (*at + sizeof(T) > s.size()) throw std::runtime_error("DecodeRun: truncated run bytes");
  T v;
  std::memcpy(&v, s.data() + *at, sizeof(T));
  *at += sizeof(T);
  return v;
}

}  // namespace

std::string EncodeRun(Outcome outcome, const Metrics& metrics) {
  std::string s;
  Put<std::int32_t>(&s, static_cast<std::int32_t>(outcome));
  Put<std::int64_t>(&s, metrics.samples);
  for (const MetricDef& def : kMetricTable) {
    const std::optional<double> v = metrics.Value(def.id);
    Put<std::uint8_t>(&s, v ? 1 : 0);
    Put<double>(&s, v.value_or(0.0));
  }
  return s;
}

void DecodeRun(const std::string& bytes, Outcome* outcome, Metrics* metrics) {
  std::size_t at = 0;
  *outcome = static_cast<Outcome>(Take<std::int32_t>(bytes, &at));
  Metrics m;
  m.samples = static_cast<long>(Take<std::int64_t>(bytes, &at));
  for (const MetricDef& def : kMetricTable) {
    const bool present = Take<std::uint8_t>(bytes, &at) != 0;
    const double v = Take<double>(bytes, &at);
    m.Set(def.id, present ? std::optional<double>(v) : std::nullopt);
  }
  if (at != bytes.size()) throw std::runtime_error("DecodeRun: trailing run bytes");
  *metrics = m;
}

std::unique_ptr<BatchEvaluator> MakeBatchEvaluator(int threads, int lanes) {
  if (threads <= 1) return std::make_unique<SerialBatchEvaluator>(lanes);
  ThreadBatchOptions o;
  o.threads = threads;
  o.lanes = lanes;
  return std::make_unique<ThreadBatchEvaluator>(o);
}

std::vector<ProblemEvaluation> EvaluateAll(const Problem& problem,
                                           const std::vector<std::vector<double>>& xs,
                                           const BatchEvaluator& evaluator) {
  std::vector<ProblemEvaluation> out(xs.size());
  evaluator.Run(xs.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) out[i] = problem.Evaluate(xs[i]);
  });
  return out;
}

}  // namespace smctune
