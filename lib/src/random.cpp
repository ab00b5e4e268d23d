#include "marsatt/random.hpp"

#include <cmath>

namespace marsatt {

namespace {
constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;  // 2^64 / phi, SplitMix64's increment
}

std::uint64_t mix64(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

CaseStream::CaseStream(std::uint64_t seed, std::uint64_t case_index, std::uint64_t input)
    : key_(mix64(mix64(mix64(seed + kGolden) + kGolden * (case_index + 1)) + kGolden * (input + 1))) {}

std::uint64_t CaseStream::bits() { return mix64(key_ + kGolden * ++counter_); }

double CaseStream::uniform() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }

double CaseStream::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

double CaseStream::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]: the log stays finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

Vec4 CaseStream::uniform_quaternion() {
  // K. Shoemake, "Uniform random rotations", Graphics Gems III (1992).
  const double u1 = uniform(), u2 = uniform(), u3 = uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  Vec4 q(a * std::sin(2.0 * kPi * u2), a * std::cos(2.0 * kPi * u2), b * std::sin(2.0 * kPi * u3),
         b * std::cos(2.0 * kPi * u3));
  if (q[0] < 0.0) q = -q;
  return q;
}

Vec3 CaseStream::uniform_mrp() {
  const Vec4 q = uniform_quaternion();
  return q.tail<3>() / (1.0 + q[0]);
}

}  // namespace marsatt
