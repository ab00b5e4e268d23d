#pragma once
// The batch engine's number type (private to lib/src/batch): W doubles in one SIMD register,
// xsimd::batch<double, Arch>, one case per lane. Every operation is the double operation in each
// lane, so a lane gives the bits of the scalar run of its case:
// - + - * / and sqrt are IEEE-correctly rounded, in SIMD as in scalar;
// - no contraction into FMAs (the batch sources build with -ffp-contract=off, lib/CMakeLists.txt);
// - atan, the one libm function the equations call, is libm's, lane by lane;
// - a comparison gives a mask and choose() blends both sides (equations.hpp's rule).
// Eigen sees Lane as a scalar with double's costs and sums it as it sums double, in one plain
// loop (its SIMD and unroller off: EIGEN_DONT_VECTORIZE, EIGEN_UNROLLING_LIMIT=0, lib/CMakeLists.txt).
#include <xsimd/xsimd.hpp>

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace marsatt::batch {

template <class A>
struct Mask {
  xsimd::batch_bool<double, A> m;
  friend Mask operator&&(Mask a, Mask b) { return {a.m & b.m}; }
  friend Mask operator||(Mask a, Mask b) { return {a.m | b.m}; }
  friend Mask operator!(Mask a) { return {~a.m}; }
};

template <class A>
struct Lane {
  using Batch = xsimd::batch<double, A>;
  static constexpr int width = static_cast<int>(Batch::size);
  Batch v;

  Lane() : v(0.0) {}
  Lane(double x) : v(x) {}  // NOLINT: a double constant in an expression, as for double itself
  explicit Lane(Batch b) : v(b) {}

  static Lane load(const double* p) { return Lane(Batch::load_unaligned(p)); }
  void store(double* p) const { v.store_unaligned(p); }
  double lane(int i) const {
    alignas(64) double a[width];
    v.store_aligned(a);
    return a[i];
  }

  friend Lane operator+(Lane a, Lane b) { return Lane(a.v + b.v); }
  friend Lane operator-(Lane a, Lane b) { return Lane(a.v - b.v); }
  friend Lane operator*(Lane a, Lane b) { return Lane(a.v * b.v); }
  friend Lane operator/(Lane a, Lane b) { return Lane(a.v / b.v); }
  friend Lane operator+(Lane a, double b) { return Lane(a.v + Batch(b)); }
  friend Lane operator-(Lane a, double b) { return Lane(a.v - Batch(b)); }
  friend Lane operator*(Lane a, double b) { return Lane(a.v * Batch(b)); }
  friend Lane operator/(Lane a, double b) { return Lane(a.v / Batch(b)); }
  friend Lane operator+(double a, Lane b) { return Lane(Batch(a) + b.v); }
  friend Lane operator-(double a, Lane b) { return Lane(Batch(a) - b.v); }
  friend Lane operator*(double a, Lane b) { return Lane(Batch(a) * b.v); }
  friend Lane operator/(double a, Lane b) { return Lane(Batch(a) / b.v); }
  friend Lane operator-(Lane a) { return Lane(-a.v); }
  Lane& operator+=(Lane b) { return *this = *this + b; }
  Lane& operator-=(Lane b) { return *this = *this - b; }
  Lane& operator*=(Lane b) { return *this = *this * b; }
  Lane& operator/=(Lane b) { return *this = *this / b; }

  friend Mask<A> operator<(Lane a, Lane b) { return {a.v < b.v}; }
  friend Mask<A> operator>(Lane a, Lane b) { return {a.v > b.v}; }
  friend Mask<A> operator<=(Lane a, Lane b) { return {a.v <= b.v}; }
  friend Mask<A> operator>=(Lane a, Lane b) { return {a.v >= b.v}; }
  friend Mask<A> operator==(Lane a, Lane b) { return {a.v == b.v}; }
  friend Mask<A> operator!=(Lane a, Lane b) { return {a.v != b.v}; }

  friend Lane sqrt(Lane a) { return Lane(xsimd::sqrt(a.v)); }
  /// libm's atan in each lane (xsimd's own is another approximation: other bits).
  friend Lane atan(Lane a) {
    alignas(64) double x[width];
    a.v.store_aligned(x);
    for (double& xi : x) xi = std::atan(xi);
    return Lane(Batch::load_aligned(x));
  }
};

template <class A>
bool all_finite(Lane<A> a) {
  return xsimd::all(xsimd::isfinite(a.v));
}

template <class A>
Lane<A> select(Mask<A> m, Lane<A> a, Lane<A> b) {
  return Lane<A>(xsimd::select(m.m, a.v, b.v));
}
template <class A, int R, int C>
Eigen::Matrix<Lane<A>, R, C> select(Mask<A> m, const Eigen::Matrix<Lane<A>, R, C>& a,
                                    const Eigen::Matrix<Lane<A>, R, C>& b) {
  Eigen::Matrix<Lane<A>, R, C> r;
  for (int i = 0; i < R * C; ++i) r(i) = select(m, a(i), b(i));
  return r;
}

/// equations.hpp's choose for lanes: both sides computed, each lane takes its own.
template <class A, class F, class G>
auto choose(Mask<A> m, const F& then_, const G& else_) -> decltype(then_()) {
  using R = decltype(then_());
  return select(m, R(then_()), R(else_()));
}

}  // namespace marsatt::batch

namespace Eigen {
// double's costs, so that Eigen evaluates every expression as it does double's.
template <class A>
struct NumTraits<marsatt::batch::Lane<A>> : GenericNumTraits<double> {
  using Real = marsatt::batch::Lane<A>;
  using NonInteger = marsatt::batch::Lane<A>;
  using Nested = marsatt::batch::Lane<A>;
  using Literal = marsatt::batch::Lane<A>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1,
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};
// A double constant or frame times a lane vector, without promoting the double.
template <class A, typename Op>
struct ScalarBinaryOpTraits<marsatt::batch::Lane<A>, double, Op> {
  using ReturnType = marsatt::batch::Lane<A>;
};
template <class A, typename Op>
struct ScalarBinaryOpTraits<double, marsatt::batch::Lane<A>, Op> {
  using ReturnType = marsatt::batch::Lane<A>;
};
}  // namespace Eigen
