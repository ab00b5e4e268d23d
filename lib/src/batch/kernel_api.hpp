#pragma once
// A batch as the kernels take it (private to lib/src/batch): batch.cpp, built for the baseline,
// calls run_lanes<Arch>, defined in kernel_<target>.cpp for each target.
#include "marsatt/batch.hpp"

namespace marsatt::batch {

/// One batch: the run it belongs to and its cases.
struct Job {
  const SimulationConfig* cfg = nullptr;
  const IntegratorConfig* ic = nullptr;
  bool diagonal = false;
  const Case* cases = nullptr;
  int n = 0;
  const Instant* instants = nullptr;
  long long n_instants = 0;
  LaneSink* sink = nullptr;
};

template <class A>
Outcome run_lanes(const Job& job);

}  // namespace marsatt::batch
