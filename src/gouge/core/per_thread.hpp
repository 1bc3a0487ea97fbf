// A per-thread buffer (one per OpenMP thread, written by it alone) on cache lines of its own.
// Plain std::vector<std::vector<T>> puts the threads' vector headers side by side on one line,
// which every push_back writes: the threads then take the line from each other on every append
// (false sharing), which cost the contact narrow phase a third of its time on 2 threads.
#pragma once

#include <vector>

namespace gouge {

template <class T>
struct alignas(64) PerThread : std::vector<T> {};

}  // namespace gouge
