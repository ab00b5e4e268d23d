#pragma once
// Counter-based random draws for dispersion studies: every draw is a pure function of
// (seed, case, input, counter), so case i gets the same inputs on any thread, rank or machine
// count, and one input's draws do not depend on which other inputs are dispersed.
#include <cstdint>

#include "marsatt/types.hpp"

namespace marsatt {

/// The draws of one input of one case. Each call advances its own counter.
class CaseStream {
 public:
  CaseStream(std::uint64_t seed, std::uint64_t case_index, std::uint64_t input);
  std::uint64_t bits();        ///< 64 random bits
  double uniform();            ///< in [0, 1), 53 bits
  double uniform(double lo, double hi);
  double normal();             ///< standard normal (Box-Muller on two uniforms)
  Vec4 uniform_quaternion();   ///< uniform on SO(3) (Shoemake), scalar first, q0 >= 0
  Vec3 uniform_mrp();          ///< a uniformly random attitude as its short-set MRP

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

/// SplitMix64's finalizer: a bijective 64-bit mix with full avalanche.
std::uint64_t mix64(std::uint64_t x);

}  // namespace marsatt
