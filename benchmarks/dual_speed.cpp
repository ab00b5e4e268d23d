// Which dual number: marsatt's Dual<14> against Eigen's AutoDiffScalar<Matrix<double, 14, 1>>
// (unsupported/Eigen/AutoDiff) through the same templates (equations.hpp):
//  - correctness: the derivative of the round trip sigma -> [BN] -> Shepperd's quaternion ->
//    sigma, which is the identity;
//  - speed: what the sensitivities spend their time in, four right-hand sides of the rigid body
//    with the same 14 seeded inputs (where both give the same derivatives, checked), medians of
//    interleaved runs.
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

using D = Dual<14>;
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 14, 1>>;

double value(const D& x) { return x.v; }
double value(const AD& x) { return x.value(); }
double deriv(const D& x, int j) { return x.d[j]; }
double deriv(const AD& x, int j) { return x.derivatives()[j]; }
template <class T>
T seeded(double v, int j) {
  T x(v);
  if constexpr (std::is_same_v<T, D>) x.d[j] = 1.0;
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
    if constexpr (std::is_same_v<T, D>) in.I(i, i).d[6 + i] = I0(i, i);
    else in.I(i, i).derivatives()[6 + i] = I0(i, i);
  }
  in.K = seeded<T>(1.0 / 180.0, 12);
  in.P = seeded<T>(1.0 / 6.0, 13);
  return in;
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
  std::vector<double> td, ta;
  double sink = 0.0;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < periods; ++k) sink += period<D>(d.x, d.I, d.Iinv, ref, d.K, d.P, out_d);
    td.push_back(seconds_since(t0));
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < periods; ++k) sink += period<AD>(a.x, a.I, a.Iinv, ref, a.K, a.P, out_a);
    ta.push_back(seconds_since(t0));
  }
  std::sort(td.begin(), td.end());
  std::sort(ta.begin(), ta.end());
  const double md = td[td.size() / 2] / periods, ma = ta[ta.size() / 2] / periods;
  const std::string md_text = fmt::format(
      "Through the same templates (equations.hpp): the round trip sigma -> [BN] -> Shepperd's quaternion -> "
      "sigma, whose Jacobian is the identity, and four rigid-body right-hand sides with 14 derivatives (medians "
      "of {} interleaved runs of {}; {}; checksum {:.3g}).\n\n"
      "| dual number | round trip: largest error of its Jacobian | four right-hand sides [us] | ratio |\n|---|---|---|---|\n"
      "| marsatt::Dual<14> (one GCC vector, baseline x86-64 here: no target clones) | {:.2g} | {:.3f} | 1 |\n"
      "| Eigen::AutoDiffScalar<Matrix<double, 14, 1>> | {:.2g} | {:.3f} | {:.2f}x |\n",
      repeats, periods, machine(), sink, trip_d, 1e6 * md, trip_a, 1e6 * ma, ma / md);
  std::fputs(md_text.c_str(), stdout);
  write(args, "dual_speed.csv", fmt::format("type,round_trip_jacobian_error,seconds_per_four_rhs\nDual,{},{}\nAutoDiffScalar,{},{}\n",
                                            trip_d, md, trip_a, ma));
  write(args, "dual_speed.md", md_text);
  return checks.exit_code();
} catch (const std::exception& e) {
  std::fprintf(stderr, "dual_speed: %s\n", e.what());
  return 1;
}
