#pragma once
// Shared by the dynamics benchmarks: calls that alternate between two configurations, so that no library serves a
// cached result (DART keeps its results until the state changes; ArmLab's chains keep their last kinematic pass keyed
// on the bits of q, SerialChainData::MotionKey).
#include <benchmark/benchmark.h>

#include "armlab/util/types.hpp"

namespace armlab::bench {

/// Runs call(q) with q alternating between a and b.
template <class Configuration, class Call>
void alternating(benchmark::State& state, const Configuration& a, const Configuration& b, Call call) {
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    call(flip ? b : a);
  }
}

/// A second configuration 0.01 (rad or m) from q in every joint.
inline Vector shifted(const Vector& q) { return q.array() + 0.01; }

}  // namespace armlab::bench
