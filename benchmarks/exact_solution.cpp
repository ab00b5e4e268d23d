// The exact Euler-Poinsot solution on the states where it used to fail (near a pure spin, the
// separatrix, symmetric tops, rest), against an independent long-double RK4 of the quaternion
// (tests/independent/long_double_truth.hpp), with splitting exact advanced a second at a time as
// the driver does, and erk fehlberg8 at h = 1/8 s and splitting lp2 beside them.
#include <cmath>
#include <vector>

#include "independent/long_double_truth.hpp"
#include "marsatt/euler_poinsot.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "study.hpp"

using namespace marsatt;
using namespace marsatt::study;

namespace {

struct Case {
  std::string name;
  Vec3 moments;
  State x0;
  double t_end;
};

// The integrator advanced one second at a time from x0, torque-free, to t_end.
State advanced(IntegratorConfig ic, const Case& c) {
  auto integ = make_integrator(ic, RigidBody(c.moments.asDiagonal()));
  integ->reset(0.0, c.x0);
  integ->hold_input(Vec3::Zero());
  for (long k = 1; k <= std::lround(c.t_end); ++k) integ->advance(static_cast<double>(k));
  return integ->state();
}

const char* kind_name(EulerPoinsot::Kind k) {
  switch (k) {
    case EulerPoinsot::Kind::constant_rotation: return "constant rotation";
    case EulerPoinsot::Kind::symmetric_top: return "symmetric top";
    case EulerPoinsot::Kind::elliptic: return "elliptic";
    case EulerPoinsot::Kind::separatrix: return "separatrix";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv, "exact_solution: the exact torque-free solution against an independent truth");
  const Vec3 sigma0 = capstone_initial_state().head<3>();
  const double T = args.quick ? 500.0 : 6500.0;
  std::vector<Case> cases;
  for (double eps : args.quick ? std::vector<double>{1e-3, 1e-7} : std::vector<double>{1e-3, 1e-5, 1e-6, 1e-7, 1e-9, 1e-12, 0.0})
    cases.push_back({fmt::format("(2, {0}, {0}) deg/s", g(eps)), Vec3(10, 5, 7.5),
                     make_state(sigma0, Vec3(deg_to_rad(2.0), deg_to_rad(eps), deg_to_rad(eps))), T});
  cases.push_back({"the capstone's state", Vec3(10, 5, 7.5), capstone_initial_state(), T});
  cases.push_back({"symmetric top (10, 10, 5)", Vec3(10, 10, 5), capstone_initial_state(), T});
  cases.push_back({"at rest", Vec3(10, 5, 7.5), make_state(sigma0, Vec3::Zero()), T});
  cases.push_back({"spin about the middle axis", Vec3(10, 5, 7.5), make_state(sigma0, Vec3(0, 0, deg_to_rad(3.0))), T});
  // on the separatrix exactly (Delta_mid = 0 in floating point), 300 s: it leaves the unstable axis
  cases.push_back({"separatrix of (4, 5, 9)", Vec3(4, 5, 9), make_state(Vec3(0.1, 0.2, -0.3), Vec3(3.0 / 128, 0.01, 1.0 / 128)), 300.0});

  IntegratorConfig exact, lp2, f8;
  exact.kind = lp2.kind = IntegratorKind::splitting;
  exact.splitting.method = SplittingMethod::exact;
  f8.kind = IntegratorKind::erk;
  f8.erk.method = ErkMethod::fehlberg8;
  f8.erk.dt_s = 0.125;

  std::string csv = "case,kind,k2,t_end_s,exact_direct_rad,splitting_exact_rad,erk_fehlberg8_h0125_rad,splitting_lp2_rad\n";
  std::string md = "| state ω0 | kind | k² | t [s] | exact solution | splitting exact (1 s) | erk fehlberg8 (1/8 s) | splitting lp2 (1 s) |\n"
                   "|---|---|---|---|---|---|---|---|\n";
  Checks checks;
  for (const Case& c : cases) {
    const auto truth = test::torque_free_truth(c.moments, c.x0, c.t_end);
    const EulerPoinsot ep(c.moments.asDiagonal(), c.x0);
    const double e_direct = test::angle_to(ep.state(c.t_end).head<3>(), truth);
    const double e_exact = test::angle_to(advanced(exact, c).head<3>(), truth);
    const double e_f8 = test::angle_to(advanced(f8, c).head<3>(), truth);
    const double e_lp2 = test::angle_to(advanced(lp2, c).head<3>(), truth);
    csv += fmt::format("\"{}\",{},{},{},{},{},{},{}\n", c.name, kind_name(ep.kind()), g(ep.modulus_squared()), g(c.t_end),
                       g(e_direct), g(e_exact), g(e_f8), g(e_lp2));
    md += fmt::format("| {} | {} | {:.3g} | {} | {:.2g} | {:.2g} | {:.2g} | {:.2g} |\n", c.name, kind_name(ep.kind()),
                      ep.modulus_squared(), g(c.t_end), e_direct, e_exact, e_f8, e_lp2);
    // the exact solution and the method built on it to roundoff: 1e-13 rad (the separatrix
    // amplifies rounding by its exponent, about e^3 over 300 s: 1e-12)
    const double tol = c.name.rfind("separatrix", 0) == 0 ? 1e-12 : 1e-13;
    checks.within(e_direct, 0.0, tol, c.name + ": the exact solution against the truth");
    checks.within(e_exact, 0.0, tol, c.name + ": splitting exact against the truth");
    progress(c.name + " done");
  }
  write(args, "exact_solution.csv", csv);
  write(args, "exact_solution.md",
        fmt::format("### The exact torque-free solution against an independent truth\n\n"
                    "Principal angle between each attitude at t and an RK4 in long double on the quaternion at 128 "
                    "steps a second (`tests/independent/long_double_truth.hpp`, good to 2e-15 rad over 6500 s), "
                    "from σ0 = (0.3, −0.4, 0.5) with the capstone inertia unless named "
                    "(`build/benchmarks/study_exact_solution`). The integrators advance one second at a time, as a "
                    "run does. Machine: {}.\n\n{}",
                    machine(), md));
  return checks.exit_code();
} catch (const std::exception& e) {
  std::fprintf(stderr, "exact_solution: error: %s\n", e.what());
  return 1;
}
