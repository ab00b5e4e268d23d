#pragma once
#include <catch2/catch.hpp>

#include "marsatt/types.hpp"

namespace marsatt::test {

/// max |a_i - b_i| over the entries.
template <class A, class B>
double max_abs_diff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace marsatt::test
