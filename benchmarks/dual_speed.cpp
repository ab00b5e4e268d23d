// Which dual number: marsatt's Dual<14> against Eigen's AutoDiffScalar<Matrix<double, 14, 1>>
// (unsupported/Eigen/AutoDiff) through the same templates (equations.hpp):
//  - correctness: the derivative of the round trip sigma -> [BN] -> Shepperd's quaternion ->
//    sigma, which is the identity;
//  - speed: what the sensitivities spend their time in, four right-hand sides of the rigid body
//    with the same 14 seeded inputs (where both give the same derivatives, checked), medians of
//    interleaved runs, each compiled for AVX2 and for AVX-512 (as the sensitivities' dual runs
//    are) and timed where the machine has it: Dual<14, 4> for AVX2, Dual<14, 8> for AVX-512.
// Prints and saves docs/results/dual_speed.{csv,md}.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <vector>

#include "marsatt/dual.hpp"
#include "marsatt/equations.hpp"
#include "marsatt/mission.hpp"
#include "study.hpp"

using namespace marsatt;
using namespace marsatt::study;

namespace {

using D = Dual<14, 4>;
using DWide = Dual<14, 8>;
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 14, 1>>;
template <class T>
constexpr bool is_ours = !std::is_same_v<T, AD>;

template <int W>
double value(const Dual<14, W>& x) { return x.v; }
double value(const AD& x) { return x.value(); }
template <int W>
double deriv(const Dual<14, W>& x, int j) { return x.d[j]; }
double deriv(const AD& x, int j) { return x.derivatives()[j]; }
template <class T>
T seeded(double v, int j) {
  T x(v);
  if constexpr (is_ours<T>) x.d[j] = 1.0;
  else x.derivatives() = Eigen::Matrix<double, 14, 1>::Unit(j);
  return x;
}

// Four right-hand sides (an RK4 step's worth) at T with a torque made from the seeded gains.
template <class T>
double period(const eq::StateT<T>& x, const eq::Mat3T<T>& I, const eq::Mat3T<T>& Iinv, const Reference&,
              const T& K, const T& P, eq::StateT<T>& out) {
  const eq::Vec3T<T> u = -K * x.template head<3>() - P * x.template tail<3>();
  eq::StateT<T> y = x;
  for (int k = 0; k < 4; ++k) {
    const eq::StateT<T> f = eq::rigid_body_rate<T>(I, Iinv, false, y, u);
    for (int i = 0; i < 6; ++i) y[i] = x[i] + 0.25 * f[i];
  }
  out = y;
  return value(y[0]);
}

template <class T>
struct Inputs {
  eq::StateT<T> x;
  eq::Mat3T<T> I, Iinv;
  T K, P;
};

template <class T>
Inputs<T> inputs() {
  Inputs<T> in;
  const State x0 = capstone_initial_state();
  for (int i = 0; i < 6; ++i) in.x[i] = seeded<T>(x0[i], i);
  const Mat3 I0 = capstone_inertia(), Iinv0 = I0.inverse();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      in.I(r, c) = T(I0(r, c));
      in.Iinv(r, c) = T(Iinv0(r, c));
    }
  for (int i = 0; i < 3; ++i) {
    in.I(i, i) = seeded<T>(I0(i, i), 6 + i);
    if constexpr (is_ours<T>) in.I(i, i).d[6 + i] = I0(i, i);
    else in.I(i, i).derivatives()[6 + i] = I0(i, i);
  }
  in.K = seeded<T>(1.0 / 180.0, 12);
  in.P = seeded<T>(1.0 / 6.0, 13);
  return in;
}

// The timed loop, compiled for one instruction set at a time (flatten: every template inlined into
// it, as in the sensitivities' dual runs).
template <class T>
double periods_of(const Inputs<T>& in, const Reference& ref, int periods, eq::StateT<T>& out) {
  double sink = 0.0;
  for (int k = 0; k < periods; ++k) sink += period<T>(in.x, in.I, in.Iinv, ref, in.K, in.P, out);
  return sink;
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define FOR_AVX2 __attribute__((target("arch=x86-64-v3"), flatten))
#define FOR_AVX512 __attribute__((target("arch=x86-64-v4"), flatten))
bool has_avx2() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }
bool has_avx512() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512cd") &&
         __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
}
#else
#define FOR_AVX2
#define FOR_AVX512
bool has_avx2() { return true; }
bool has_avx512() { return false; }
#endif
FOR_AVX2 double avx2_ours(const Inputs<D>& in, const Reference& ref, int n, eq::StateT<D>& out) {
  return periods_of<D>(in, ref, n, out);
}
FOR_AVX2 double avx2_eigen(const Inputs<AD>& in, const Reference& ref, int n, eq::StateT<AD>& out) {
  return periods_of<AD>(in, ref, n, out);
}
FOR_AVX512 double avx512_ours(const Inputs<DWide>& in, const Reference& ref, int n, eq::StateT<DWide>& out) {
  return periods_of<DWide>(in, ref, n, out);
}
FOR_AVX512 double avx512_eigen(const Inputs<AD>& in, const Reference& ref, int n, eq::StateT<AD>& out) {
  return periods_of<AD>(in, ref, n, out);
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv, "dual_speed: marsatt's dual number against Eigen's AutoDiffScalar");
  const int periods = args.quick ? 2000 : 20000, repeats = args.quick ? 3 : 15;
  const MissionGeometry geo{capstone_lmo(), capstone_gmo()};
  const Reference ref = geo.reference(Mode::nadir, geo.at(330.0));
  const Inputs<D> d = inputs<D>();
  const Inputs<AD> a = inputs<AD>();
  eq::StateT<D> out_d;
  eq::StateT<AD> out_a;
  Checks checks;
  (void)period<D>(d.x, d.I, d.Iinv, ref, d.K, d.P, out_d);
  (void)period<AD>(a.x, a.I, a.Iinv, ref, a.K, a.P, out_a);
  double worst = 0.0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 14; ++j) worst = std::max(worst, std::abs(deriv(out_d[i], j) - deriv(out_a[i], j)));
  checks.expect(worst < 1e-12, fmt::format("the two give the same derivatives of the right-hand sides (largest difference {:.2g})", worst));
  // The round trip sigma -> [BN] -> quaternion -> sigma: its Jacobian is the identity.
  auto round_trip = [](auto tag) {
    using T = decltype(tag);
    const eq::Vec3T<T> s(seeded<T>(0.3, 0), seeded<T>(-0.4, 1), seeded<T>(0.5, 2));
    const eq::Vec3T<T> back = eq::dcm_to_mrp<T>(eq::mrp_to_dcm<T>(s));
    double worst_entry = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) worst_entry = std::max(worst_entry, std::abs(deriv(back[i], j) - (i == j ? 1.0 : 0.0)));
    return worst_entry;
  };
  const double trip_d = round_trip(D{}), trip_a = round_trip(AD{});
  checks.expect(trip_d < 1e-12, fmt::format("Dual: the round trip's Jacobian is the identity (largest error {:.2g})", trip_d));
  // Medians of interleaved runs, ours then Eigen's, per instruction set.
  struct Row {
    std::string isa, ours;
    double ours_s, eigen_s;
  };
  std::vector<Row> rows;
  double sink = 0.0;
  auto time_pair = [&](const std::string& isa, const std::string& ours, auto run_ours, auto run_eigen) {
    std::vector<double> to, te;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      sink += run_ours();
      to.push_back(seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      sink += run_eigen();
      te.push_back(seconds_since(t0));
    }
    std::sort(to.begin(), to.end());
    std::sort(te.begin(), te.end());
    rows.push_back({isa, ours, to[to.size() / 2] / periods, te[te.size() / 2] / periods});
  };
  if (has_avx2())
    time_pair("AVX2", "Dual<14, 4>", [&] { return avx2_ours(d, ref, periods, out_d); },
              [&] { return avx2_eigen(a, ref, periods, out_a); });
  if (has_avx512()) {
    const Inputs<DWide> w = inputs<DWide>();
    eq::StateT<DWide> out_w;
    time_pair("AVX-512", "Dual<14, 8>", [&] { return avx512_ours(w, ref, periods, out_w); },
              [&] { return avx512_eigen(a, ref, periods, out_a); });
  }
  std::string md_text = fmt::format(
      "Through the same templates (equations.hpp): the round trip sigma -> [BN] -> Shepperd's quaternion -> "
      "sigma, whose Jacobian is the identity, and four rigid-body right-hand sides with 14 derivatives, compiled "
      "for each instruction set the machine has (medians of {} interleaved runs of {}; {}; checksum {:.3g}).\n\n"
      "Round trip, largest error of its Jacobian: marsatt::Dual {:.2g}, Eigen::AutoDiffScalar {:.2g}.\n\n"
      "| instruction set | marsatt's dual | four right-hand sides [us] | Eigen::AutoDiffScalar<Matrix<double, 14, 1>> [us] | Eigen's / ours |\n"
      "|---|---|---|---|---|\n",
      repeats, periods, machine(), sink, trip_d, trip_a);
  std::string csv = "instruction_set,type,round_trip_jacobian_error,seconds_per_four_rhs\n";
  for (const Row& r : rows) {
    md_text += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.2f}x |\n", r.isa, r.ours, 1e6 * r.ours_s, 1e6 * r.eigen_s,
                           r.eigen_s / r.ours_s);
    csv += fmt::format("{},Dual,{},{}\n{},AutoDiffScalar,{},{}\n", r.isa, trip_d, r.ours_s, r.isa, trip_a, r.eigen_s);
  }
  std::fputs(md_text.c_str(), stdout);
  write(args, "dual_speed.csv", csv);
  write(args, "dual_speed.md", md_text);
  return checks.exit_code();
} catch (const std::exception& e) {
  std::fprintf(stderr, "dual_speed: %s\n", e.what());
  return 1;
}
