// A plain worker pool for the per-trace loops of `batch` and `eval`: `jobs` threads take the
// indices 0..n-1 in increasing order, one at a time, and call `work(i)` for each. `work` must not
// throw (catch per item) and must only touch state of item i, or lock.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace walkcompass::cli {

/// Threads to use for `requested` (0 = one per hardware thread), never more than `items`.
inline unsigned job_count(unsigned requested, std::size_t items) {
  unsigned n = requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  if (items < n) n = static_cast<unsigned>(std::max<std::size_t>(items, 1));
  return n;
}

template <class Work>
void parallel_for(std::size_t n, unsigned jobs, Work&& work) {
  if (jobs <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) work(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) work(i);
  };
  std::vector<std::thread> pool;
  pool.reserve(jobs - 1);
  for (unsigned k = 1; k < jobs; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace walkcompass::cli
