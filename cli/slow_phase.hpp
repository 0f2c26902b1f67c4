#pragma once
// A notice for a long phase that has no progress of its own (a tune's set-up): the user hears
// within 2 s that the tool is at work, and how long it has been.

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>
#include <utility>

namespace smctune {

/// Prints "TEXT (N s)" to out once a phase has lasted `first` (2 s), then every `every` (10 s),
/// until destroyed; a phase that ends or fails sooner prints nothing, so bad input still gets
/// its one line. out == nullptr: prints nothing (an MPI server rank). Nothing else may write to
/// out while it lives.
class SlowPhaseNotice {
 public:
  SlowPhaseNotice(std::ostream* out, std::string text,
                  std::chrono::milliseconds first = std::chrono::seconds(2),
                  std::chrono::milliseconds every = std::chrono::seconds(10)) {
    if (!out) return;
    thread_ = std::thread([this, out, text = std::move(text), first, every] {
      const auto t0 = std::chrono::steady_clock::now();
      std::unique_lock<std::mutex> lk(mu_);
      for (auto wait = first;; wait = every) {
        if (cv_.wait_for(lk, wait, [this] { return done_; })) return;
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        *out << text << " (" << std::lround(s) << " s)\n" << std::flush;
      }
    });
  }
  ~SlowPhaseNotice() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lk(mu_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  SlowPhaseNotice(const SlowPhaseNotice&) = delete;
  SlowPhaseNotice& operator=(const SlowPhaseNotice&) = delete;

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace smctune
