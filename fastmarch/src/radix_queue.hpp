#pragma once
/// \file radix_queue.hpp
/// A monotone priority queue (radix heap, Ahuja, Mehlhorn, Orlin and Tarjan, "Faster
/// algorithms for the shortest path problem", J. ACM 1990) over double keys, for fast
/// marching: the values a marcher pushes never fall below the value it last accepted.
///
/// Keys are the doubles' bit patterns mapped to ordered 64-bit integers. Bucket 0 holds the
/// entries equal to the last extracted key; bucket b >= 1 those whose highest bit differing
/// from it is bit b - 1. Push is O(1); extracting redistributes one bucket, so an entry moves
/// at most 64 times. A push below the last extracted key (a new source seeded into a
/// propagation that already ran) re-bases the queue: every entry is re-bucketed, O(size).

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

namespace riemesh::fastmarch::detail {

/// Entry of a marcher's queue: a node's value when it was pushed.
struct QueueEntry {
    double value;
    std::uint32_t node;
};

class RadixHeap {
public:
    bool empty() const { return size_ == 0; }
    std::size_t size() const { return size_; }
    /// The smallest entry (ties in any order). Not empty() required.
    const QueueEntry& top() const {
        settle();
        return buckets_[0].back();
    }
    void pop() {
        settle();
        buckets_[0].pop_back();
        if (--size_ == 0) last_ = 0;
    }
    void push(const QueueEntry& e) {
        const std::uint64_t k = key(e.value);
        if (k < last_) rebase(k);
        buckets_[bucketOf(k)].push_back(e);
        ++size_;
    }
    void clear() {
        for (auto& b : buckets_) b.clear();
        size_ = 0;
        last_ = 0;
    }
    /// Bytes held by the buckets.
    std::size_t bytes() const {
        std::size_t n = 0;
        for (const auto& b : buckets_) n += b.capacity() * sizeof(QueueEntry);
        return n;
    }

private:
    static std::uint64_t key(double v) {
        std::uint64_t u = 0;
        std::memcpy(&u, &v, sizeof u);
        return (u >> 63) ? ~u : (u | (std::uint64_t(1) << 63));
    }
    std::size_t bucketOf(std::uint64_t k) const {
        return k == last_ ? 0 : std::size_t(64 - std::countl_zero(k ^ last_));
    }
    /// Moves the smallest bucket's entries down after making its minimum the new base.
    void settle() const {
        if (!buckets_[0].empty()) return;
        std::size_t b = 1;
        while (buckets_[b].empty()) ++b;
        std::vector<QueueEntry>& from = buckets_[b];
        std::uint64_t lo = key(from.front().value);
        for (const QueueEntry& e : from) lo = std::min(lo, key(e.value));
        last_ = lo;
        for (const QueueEntry& e : from) buckets_[bucketOf(key(e.value))].push_back(e);
        from.clear();
    }
    void rebase(std::uint64_t k) {
        std::vector<QueueEntry> all;
        all.reserve(size_);
        for (auto& b : buckets_) {
            all.insert(all.end(), b.begin(), b.end());
            b.clear();
        }
        last_ = k;
        for (const QueueEntry& e : all) buckets_[bucketOf(key(e.value))].push_back(e);
    }

    mutable std::array<std::vector<QueueEntry>, 65> buckets_;
    mutable std::uint64_t last_ = 0;
    std::size_t size_ = 0;
};

}  // namespace riemesh::fastmarch::detail
