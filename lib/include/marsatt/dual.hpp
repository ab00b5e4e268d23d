#pragma once
// A forward-mode dual number with N derivative directions, for exact derivatives through the
// equations of equations.hpp: each operation computes the value as double does (Eigen sums every
// number type in one order, lib/CMakeLists.txt: the values are double's to the bit), and the
// derivatives by the chain rule alongside.
//
// Why not Eigen's AutoDiffScalar<Matrix<double, N, 1>>: benchmarks/dual_speed runs both through the
// same templates. AutoDiffScalar gets the Jacobian of the round trip sigma -> [BN] -> Shepperd's
// quaternion -> sigma (the identity) wrong by 0.91, and takes 1.5x (AVX2) to 2.9x (AVX-512) as
// long on the rigid body's right-hand sides, where both agree; see docs/sensitivity.md.
#include <array>
#include <cmath>

#include <Eigen/Core>

namespace marsatt {

namespace detail {
// The derivatives as chunks of W doubles, padded to whole chunks: each operation is one
// instruction per chunk when W is the vector unit's width (4 for AVX2, 8 for AVX-512), where a
// loop of 14 was left scalar by the vectoriser. The width must match the unit: GCC builds a
// vector wider than the unit each time it is multiplied by a scalar in memory, one lane at a
// time, then loads it whole, a stalled load (docs/sensitivity.md, "Cost"). The padding lanes
// stay 0.
template <int N, int W>
struct Lanes {
  static constexpr int width = W;
  static constexpr int chunks = (N + width - 1) / width;
  typedef double Chunk __attribute__((vector_size(width * sizeof(double)), aligned(sizeof(double))));
  Chunk c[chunks]{};

  double& operator[](int i) { return reinterpret_cast<double*>(c)[i]; }
  double operator[](int i) const { return reinterpret_cast<const double*>(c)[i]; }

  friend Lanes operator+(const Lanes& a, const Lanes& b) {
    Lanes r;
    for (int k = 0; k < chunks; ++k) r.c[k] = a.c[k] + b.c[k];
    return r;
  }
  friend Lanes operator-(const Lanes& a, const Lanes& b) {
    Lanes r;
    for (int k = 0; k < chunks; ++k) r.c[k] = a.c[k] - b.c[k];
    return r;
  }
  friend Lanes operator-(const Lanes& a) {
    Lanes r;
    for (int k = 0; k < chunks; ++k) r.c[k] = -a.c[k];
    return r;
  }
  friend Lanes operator*(const Lanes& a, double b) {
    Lanes r;
    for (int k = 0; k < chunks; ++k) r.c[k] = a.c[k] * b;
    return r;
  }
  friend Lanes operator*(double a, const Lanes& b) {
    Lanes r;
    for (int k = 0; k < chunks; ++k) r.c[k] = a * b.c[k];
    return r;
  }
  Lanes& operator+=(const Lanes& b) {
    for (int k = 0; k < chunks; ++k) c[k] += b.c[k];
    return *this;
  }
  Lanes& operator-=(const Lanes& b) {
    for (int k = 0; k < chunks; ++k) c[k] -= b.c[k];
    return *this;
  }
  Lanes& operator*=(double b) {
    for (int k = 0; k < chunks; ++k) c[k] *= b;
    return *this;
  }
};
}  // namespace detail

/// N derivative directions in chunks of W doubles (4: AVX2's width, the default; 8 for AVX-512).
template <int N, int W = 4>
struct Dual {
  using Derivatives = detail::Lanes<N, W>;
  double v = 0.0;      ///< the value
  Derivatives d{};     ///< d v / d p_i in lanes 0 .. N-1

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: a constant converts implicitly, as in Eigen's T(0)
  /// The input p_i itself: value x, derivative e_i.
  static Dual variable(double x, int i) {
    Dual r(x);
    r.d[i] = 1.0;
    return r;
  }

  Dual& operator+=(const Dual& b) {
    v += b.v;
    d += b.d;
    return *this;
  }
  Dual& operator-=(const Dual& b) {
    v -= b.v;
    d -= b.d;
    return *this;
  }
  Dual& operator*=(const Dual& b) { return *this = *this * b; }
  Dual& operator/=(const Dual& b) { return *this = *this / b; }
  Dual& operator+=(double b) {
    v += b;
    return *this;
  }
  Dual& operator*=(double b) {
    v *= b;
    d *= b;
    return *this;
  }

  friend Dual operator-(const Dual& a) {
    Dual r;
    r.v = -a.v;
    r.d = -a.d;
    return r;
  }
  friend Dual operator+(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v + b.v;
    r.d = a.d + b.d;
    return r;
  }
  friend Dual operator-(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v - b.v;
    r.d = a.d - b.d;
    return r;
  }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v * b.v;
    r.d = a.d * b.v + a.v * b.d;
    return r;
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v / b.v;
    const double inv = 1.0 / b.v;
    r.d = (a.d - r.v * b.d) * inv;
    return r;
  }
  friend Dual operator+(const Dual& a, double b) {
    Dual r = a;
    r.v = a.v + b;
    return r;
  }
  friend Dual operator+(double a, const Dual& b) {
    Dual r = b;
    r.v = a + b.v;
    return r;
  }
  friend Dual operator-(const Dual& a, double b) {
    Dual r = a;
    r.v = a.v - b;
    return r;
  }
  friend Dual operator-(double a, const Dual& b) {
    Dual r;
    r.v = a - b.v;
    r.d = -b.d;
    return r;
  }
  friend Dual operator*(const Dual& a, double b) {
    Dual r;
    r.v = a.v * b;
    r.d = a.d * b;
    return r;
  }
  friend Dual operator*(double a, const Dual& b) {
    Dual r;
    r.v = a * b.v;
    r.d = a * b.d;
    return r;
  }
  friend Dual operator/(const Dual& a, double b) {
    Dual r;
    r.v = a.v / b;
    const double inv = 1.0 / b;
    r.d = a.d * inv;
    return r;
  }
  friend Dual operator/(double a, const Dual& b) {
    Dual r;
    r.v = a / b.v;
    const double k = -r.v / b.v;
    r.d = k * b.d;
    return r;
  }

  // Comparisons look at the value: a branch or select on them takes the value's side.
  friend bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
  friend bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
  friend bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }
  friend bool operator==(const Dual& a, const Dual& b) { return a.v == b.v; }
  friend bool operator!=(const Dual& a, const Dual& b) { return a.v != b.v; }
  friend bool operator<(const Dual& a, double b) { return a.v < b; }
  friend bool operator>(const Dual& a, double b) { return a.v > b; }
  friend bool operator<=(const Dual& a, double b) { return a.v <= b; }
  friend bool operator>=(const Dual& a, double b) { return a.v >= b; }
  friend bool operator==(const Dual& a, double b) { return a.v == b; }
  friend bool operator!=(const Dual& a, double b) { return a.v != b; }

  // The functions the equations use, each with its derivative f'(v).
  friend Dual chain(const Dual& a, double value, double slope) {
    Dual r;
    r.v = value;
    r.d = slope * a.d;
    return r;
  }
  friend Dual sqrt(const Dual& a) {
    const double s = std::sqrt(a.v);
    return chain(a, s, 0.5 / s);
  }
  friend Dual sin(const Dual& a) { return chain(a, std::sin(a.v), std::cos(a.v)); }
  friend Dual cos(const Dual& a) { return chain(a, std::cos(a.v), -std::sin(a.v)); }
  friend Dual atan(const Dual& a) { return chain(a, std::atan(a.v), 1.0 / (1.0 + a.v * a.v)); }
  friend Dual abs(const Dual& a) { return a.v < 0.0 ? -a : a; }
  friend bool isfinite(const Dual& a) {
    bool ok = std::isfinite(a.v);
    for (int i = 0; i < N; ++i) ok = ok && std::isfinite(a.d[i]);
    return ok;
  }
};

/// The value of a double or a dual.
inline double value_of(double x) { return x; }
template <int N, int W>
double value_of(const Dual<N, W>& x) {
  return x.v;
}

}  // namespace marsatt

namespace Eigen {
template <int N, int W>
struct NumTraits<marsatt::Dual<N, W>> : GenericNumTraits<double> {
  using Real = marsatt::Dual<N, W>;
  using NonInteger = marsatt::Dual<N, W>;
  using Nested = marsatt::Dual<N, W>;
  using Literal = marsatt::Dual<N, W>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = N + 1,
    MulCost = 2 * N + 1,
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};
// A double constant times a dual vector, without promoting the constant.
template <int N, int W, typename Op>
struct ScalarBinaryOpTraits<marsatt::Dual<N, W>, double, Op> {
  using ReturnType = marsatt::Dual<N, W>;
};
template <int N, int W, typename Op>
struct ScalarBinaryOpTraits<double, marsatt::Dual<N, W>, Op> {
  using ReturnType = marsatt::Dual<N, W>;
};
}  // namespace Eigen
