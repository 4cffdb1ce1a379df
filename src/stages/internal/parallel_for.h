// Deterministic chunked parallel loop (results must not depend on the split).
#pragma once

#include <algorithm>
#include <cstdlib>
#include <thread>
#include <vector>

namespace scan2bim::stages::internal {

// Worker threads of the stages: the cores, or $SCAN2BIM_THREADS when set (the
// determinism test compares 1, 2 and 3; results must not depend on it).
inline size_t WorkerThreads() {
  static const size_t n = [] {
    const char* env = std::getenv("SCAN2BIM_THREADS");
    const int given = env ? std::atoi(env) : 0;
    return given > 0 ? static_cast<size_t>(given)
                     : static_cast<size_t>(std::max(1u, std::thread::hardware_concurrency()));
  }();
  return n;
}

// Runs f(begin, end) over [0, n) on the machine's cores in contiguous chunks
// (on the caller's thread when n < min_n: threads cost more than short work).
template <class F>
void ParallelFor(size_t n, F&& f, size_t min_n = 20000) {
  const size_t threads = WorkerThreads();
  if (n < min_n || threads == 1) {
    f(size_t(0), n);
    return;
  }
  std::vector<std::thread> pool;
  size_t chunk = (n + threads - 1) / threads;
  for (size_t t = 0; t < threads; ++t) {
    size_t b = t * chunk, e = std::min(n, b + chunk);
    if (b < e) pool.emplace_back([&f, b, e] { f(b, e); });
  }
  for (auto& th : pool) th.join();
}

// std::sort on the cores: contiguous parts sorted at once, then merged. The
// result is std::sort's whenever `less` is a strict total order (no two
// elements equivalent), as in every caller.
template <class It, class Less>
void ParallelSort(It first, It last, Less less) {
  const size_t n = static_cast<size_t>(last - first), parts = WorkerThreads();
  if (n < 100000 || parts == 1) {
    std::sort(first, last, less);
    return;
  }
  std::vector<size_t> cut(parts + 1);
  for (size_t t = 0; t <= parts; ++t) cut[t] = n * t / parts;
  std::vector<std::thread> pool;
  for (size_t t = 0; t < parts; ++t)
    pool.emplace_back([&, t] { std::sort(first + cut[t], first + cut[t + 1], less); });
  for (auto& th : pool) th.join();
  for (size_t w = 1; w < parts; w *= 2)
    for (size_t t = 0; t + w < parts; t += 2 * w)
      std::inplace_merge(first + cut[t], first + cut[t + w],
                         first + cut[std::min(parts, t + 2 * w)], less);
}

}  // namespace scan2bim::stages::internal
