#pragma once
// A fixed pool for independent jobs whose results are stored by index, so they do not depend on
// the number of threads or on the order in which jobs finish.

#include <cstddef>
#include <functional>

namespace smctune {

/// Runs job(0), ..., job(n - 1) on min(threads, n) threads (the caller's among them; threads
/// >= 1). Every job runs even if some throw; then the exception of the lowest failing index is
/// rethrown.
void ParallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job);

}  // namespace smctune
