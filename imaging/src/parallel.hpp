#pragma once
/// \file parallel.hpp (private)
/// Deterministic data parallelism for the image pipeline: a range is cut into fixed chunks
/// (their size does not depend on the thread count) and the chunks are shared among threads.
/// Work that writes disjoint outputs per index, or per-chunk partial results combined in chunk
/// order afterwards, then gives the same bits whatever the thread count.

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace riemesh::imaging::detail {

/// Threads to use: `requested` when > 0, else the cores this process may run on (its CPU
/// affinity, as taskset, cpusets and Slurm set it; the hardware's count when unknown), at least 1.
inline int resolveThreads(int requested) {
    if (requested > 0) return requested;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (::sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
    return std::max(1, int(std::thread::hardware_concurrency()));
}

/// Calls fn(chunk, begin, end) for the chunks [k * chunk, min((k + 1) * chunk, n)) of [0, n),
/// on up to `threads` threads (the calling one included). Returns the number of chunks.
/// fn must not throw.
template <class F>
std::size_t parallelChunks(std::size_t n, std::size_t chunk, int threads, F&& fn) {
    const std::size_t chunks = chunk == 0 ? 0 : (n + chunk - 1) / chunk;
    auto run = [&](std::size_t k) { fn(k, k * chunk, std::min(n, (k + 1) * chunk)); };
    const int t = int(std::min<std::size_t>(std::size_t(std::max(threads, 1)), chunks));
    if (t <= 1) {
        for (std::size_t k = 0; k < chunks; ++k) run(k);
        return chunks;
    }
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t k = next++; k < chunks; k = next++) run(k);
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < t; ++i) pool.emplace_back(worker);
    worker();
    for (std::thread& th : pool) th.join();
    return chunks;
}

}  // namespace riemesh::imaging::detail
