// Sensitivities of a scenario, the LinCov of a sweep spec, the Monte Carlo of the same outputs,
// and their tables.
#include "marsatt/studies/lincov.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "marsatt/errors.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/studies/scenario.hpp"

namespace marsatt::studies {

SensitivityResult scenario_sensitivity(const Scenario& s) {
  const SimulationConfig cfg = s.simulation();
  const IntegratorConfig ic = s.integrator_config();
  try {
    check_sensitivity_supported(cfg, ic);
  } catch (const InvalidSetting& e) {
    throw InputError(std::string("sensitivity: ") + e.setting() + ": " + e.what());
  }
  return sensitivity(cfg, ic);
}

namespace {

// Short column heads of the inputs, for tables 80-odd characters wide.
constexpr const char* kShort[kSensitivityInputs] = {"th_1", "th_2", "th_3", "w_1", "w_2", "w_3", "I_1",
                                                    "I_2",  "I_3",  "m_1",  "m_2",  "m_3", "K",   "P"};

std::string where(const Checkpoint& c) {
  return c.final ? fmt::format("t = {} s, the end ({} mode)", c.t, mode_name(c.mode))
                 : fmt::format("t = {} s, the end of a {} interval", c.t, mode_name(c.mode));
}

}  // namespace

std::string sensitivity_text(const SensitivityResult& r, const std::string& label, const std::string& integrator) {
  std::string o = fmt::format("marsatt sensitivity: {}, {}\n", label, integrator);
  o += fmt::format("  d output / d input at {} checkpoints (the last recorded sample of each mode interval)\n",
                   r.checkpoints.size());
  o += "  inputs: th = theta_BN0 [rad], w = omega_BN_B0 [rad/s], I = inertia_rel, m = misalignment [rad], K = K_rel, P = P_rel\n";
  o += fmt::format("  nominal gains K = {:.6g} N m, P = {:.6g} N m s\n", r.gains.K, r.gains.P);
  o += "  th_k: the body turned by -th_k about b_k; m_k: the principal axes turned by +m_k about b_k\n";
  for (int k = 0; k < 3; ++k) {
    const Vec3 a = r.principal.axes_B.col(k);
    o += fmt::format("  I_{}: the principal moment {:.6g} kg m^2 about ({:.6g}, {:.6g}, {:.6g}) in B, times (1 + I_{})\n",
                     k + 1, r.principal.moments[k], a[0], a[1], a[2], k + 1);
  }
  for (const Checkpoint& c : r.checkpoints) {
    o += fmt::format("\n{}\n  {:<19}{:>11}", where(c), "output", "value");
    for (const char* h : kShort) o += fmt::format("{:>10}", h);
    o += "\n";
    for (int i = 0; i < kSensitivityOutputs; ++i) {
      o += fmt::format("  {:<19}{:>11.3e}", sensitivity_outputs()[i].name, c.value[i]);
      for (int j = 0; j < kSensitivityInputs; ++j) o += fmt::format("{:>10.2e}", c.jacobian(i, j));
      o += "\n";
    }
  }
  return o;
}

nlohmann::ordered_json sensitivity_json(const SensitivityResult& r, const std::string& label,
                                        const std::string& integrator) {
  nlohmann::ordered_json j;
  j["scenario"] = label;
  j["integrator"] = integrator;
  j["gains"] = {{"K", r.gains.K}, {"P", r.gains.P}};
  auto names = [](const auto& list) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const SensitivityName& n : list)
      a.push_back({{"name", std::string(n.name)}, {"unit", std::string(n.unit)}, {"what", std::string(n.what)}});
    return a;
  };
  j["inputs"] = names(sensitivity_inputs());
  for (int k = 0; k < 3; ++k) {  // inertia_rel_k: which moment it scales, and about which axis
    nlohmann::ordered_json& in = j["inputs"][static_cast<std::size_t>(6 + k)];  // inputs 7..9
    in["moment_kg_m2"] = r.principal.moments[k];
    const Vec3 a = r.principal.axes_B.col(k);
    in["axis_B"] = {a[0], a[1], a[2]};
  }
  j["outputs"] = names(sensitivity_outputs());
  j["checkpoints"] = nlohmann::ordered_json::array();
  for (const Checkpoint& c : r.checkpoints) {
    nlohmann::ordered_json cj;
    cj["t"] = c.t;
    cj["mode"] = std::string(mode_name(c.mode));
    cj["final"] = c.final;
    cj["value"] = std::vector<double>(c.value.data(), c.value.data() + kSensitivityOutputs);
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int i = 0; i < kSensitivityOutputs; ++i) {
      std::vector<double> row(kSensitivityInputs);
      for (int k = 0; k < kSensitivityInputs; ++k) row[static_cast<std::size_t>(k)] = c.jacobian(i, k);
      rows.push_back(row);
    }
    cj["jacobian"] = rows;  // rows: outputs, columns: inputs
    j["checkpoints"].push_back(cj);
  }
  return j;
}

std::string sensitivity_csv(const SensitivityResult& r) {
  std::string o = "t,mode,output,value";
  for (const SensitivityName& n : sensitivity_inputs()) o += fmt::format(",d_{}", n.name);
  o += "\n";
  for (const Checkpoint& c : r.checkpoints)
    for (int i = 0; i < kSensitivityOutputs; ++i) {
      o += fmt::format("{},{},{},{}", c.t, mode_name(c.mode), sensitivity_outputs()[i].name, c.value[i]);
      for (int k = 0; k < kSensitivityInputs; ++k) o += fmt::format(",{}", c.jacobian(i, k));
      o += "\n";
    }
  return o;
}

InputVector input_sigmas(const Dispersion& d, const Scenario& point) {
  auto refuse = [](const std::string& key, const std::string& what) {
    throw InputError("lincov: sweep.dispersion." + key + ": " + what +
                     " is not a linear neighbourhood of the scenario; a LinCov takes normal dispersions only");
  };
  if (d.sigma_BN0_uniform) refuse("sigma_BN0", "a uniformly random attitude");
  if (d.omega_deg_s.kind == Law::Kind::uniform) refuse("omega_BN_B0_uniform_deg_s", "a uniform law");
  if (d.inertia_rel.kind == Law::Kind::uniform) refuse("inertia_rel_uniform", "a uniform law");
  if (d.gains_rel.kind == Law::Kind::uniform) refuse("gains_rel_uniform", "a uniform law");
  if (!d.control_periods_s.empty()) refuse("control_period_s", "a choice among control periods");
  InputVector s = InputVector::Zero();
  s.segment<3>(0).setConstant(deg_to_rad(d.sigma_BN0_sigma_deg));
  if (d.omega_deg_s.active())
    for (int i = 0; i < 3; ++i) s[3 + i] = deg_to_rad(d.omega_deg_s.width[i]);
  if (d.inertia_rel.active()) s.segment<3>(6) = d.inertia_rel.width;
  s.segment<3>(9).setConstant(deg_to_rad(d.inertia_misalignment_sigma_deg));
  if (d.gains_rel.active() && point.law == "pd") {  // the sweep disperses the gains of pd only
    s[12] = d.gains_rel.width[0];
    s[13] = d.gains_rel.width[1];
  }
  return s;
}

LinCov lincov(const SweepSpec& spec, std::size_t point) {
  LinCov l;
  l.point = point;
  const Scenario& s = spec.points.at(point);
  l.input_sigma = input_sigmas(spec.dispersion, s);
  const InputVector var = l.input_sigma.cwiseAbs2();
  for (const Checkpoint& c : scenario_sensitivity(s).checkpoints) {
    LinCovCheckpoint o;
    o.t = c.t;
    o.mode = c.mode;
    o.final = c.final;
    o.nominal = c.value;
    for (int i = 0; i < kSensitivityOutputs; ++i) {
      const InputVector contribution = c.jacobian.row(i).transpose().cwiseAbs2().cwiseProduct(var);
      const double v = contribution.sum();  // J diag(s^2) J^T, its diagonal
      o.sigma[i] = std::sqrt(v);
      if (v > 0.0) o.share.row(i) = (contribution / v).transpose();
    }
    // sigma_BR's covariance J diag(s^2) J^T, and its spread across the nominal direction: the part
    // a norm takes in at second order
    const Eigen::Matrix<double, 3, kSensitivityInputs> J_BR = c.jacobian.middleRows<3>(6);
    const Mat3 C = J_BR * var.asDiagonal() * J_BR.transpose();
    const Vec3 n = o.nominal.segment<3>(6).normalized();
    const double across = std::sqrt(std::max(0.0, C.trace() - n.dot(C * n)));
    o.pointing_error_linear = across < 0.1 * o.nominal.segment<3>(6).norm();
    l.checkpoints.push_back(o);
  }
  return l;
}

std::vector<MonteCarloCheckpoint> monte_carlo(const SweepSpec& spec, std::size_t point, int threads, long long* skipped) {
  const long long n = spec.cases;
  std::vector<std::vector<Checkpoint>> runs(static_cast<std::size_t>(n));
  std::atomic<long long> next{0};
  std::exception_ptr failure;
  std::mutex failure_lock;
  auto worker = [&] {
    for (long long c = next++; c < n; c = next++) {
      try {
        const Scenario s = dispersed_scenario(spec, static_cast<long long>(point) * spec.cases + c);
        SimulationConfig cfg;
        try {
          cfg = s.simulation();
        } catch (const InputError&) {
          if (skipped == nullptr) throw;
          continue;  // left out: runs[c] stays empty
        }
        const RigidBody body(cfg.inertia_B);
        auto integ = make_integrator(s.integrator_config(), body);
        CheckpointRecorder rec;
        simulate(cfg, *integ, &rec);
        runs[static_cast<std::size_t>(c)] = std::move(rec.checkpoints);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_lock);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::max(1, threads); ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  // An MRP near |sigma| = 1 (the sun frame's sigma_RN is a half turn) ends in either set: each
  // case's sigma_BN and sigma_BR are taken in the set nearer the nominal run's, so that the
  // statistics are those of the attitude, not of the set's switch.
  const Scenario& s0 = spec.points.at(point);
  const SimulationConfig cfg0 = s0.simulation();
  const RigidBody body0(cfg0.inertia_B);
  auto integ0 = make_integrator(s0.integrator_config(), body0);
  CheckpointRecorder nominal;
  simulate(cfg0, *integ0, &nominal);
  std::erase_if(runs, [](const std::vector<Checkpoint>& r) { return r.empty(); });
  if (skipped != nullptr) *skipped = n - static_cast<long long>(runs.size());
  if (runs.empty()) throw InputError("lincov: every dispersed case of the Monte Carlo is invalid");
  for (auto& r : runs)
    for (std::size_t k = 0; k < r.size() && k < nominal.checkpoints.size(); ++k)
      for (int at : {0, 6}) {
        const Vec3 mine = r[k].value.segment<3>(at), near = nominal.checkpoints[k].value.segment<3>(at);
        if (mine.squaredNorm() > 0.0 && (mrp_shadow(mine) - near).norm() < (mine - near).norm())
          r[k].value.segment<3>(at) = mrp_shadow(mine);
      }
  const std::size_t m = runs.front().size();
  std::vector<MonteCarloCheckpoint> out(m);
  for (std::size_t k = 0; k < m; ++k) {
    OutputVector sum = OutputVector::Zero(), sq = OutputVector::Zero();
    for (const auto& r : runs) sum += r.at(k).value;
    const auto runs_n = static_cast<double>(runs.size());
    out[k].mean = sum / runs_n;
    for (const auto& r : runs) sq += (r.at(k).value - out[k].mean).cwiseAbs2();
    out[k].sigma = (sq / std::max(runs_n - 1.0, 1.0)).cwiseSqrt();
  }
  return out;
}

namespace {
// The Monte Carlo's mean less the nominal, in its standard deviations: the sample mean of a
// linear output is the nominal to sigma / sqrt(n); curvature moves it by about half the second
// derivative times the variance.
double mean_offset(const MonteCarloCheckpoint& m, const LinCovCheckpoint& c, int i) {
  return (m.mean[i] - c.nominal[i]) / m.sigma[i];
}
}  // namespace

std::string lincov_text(const SweepSpec& spec, const LinCov& l, const std::vector<MonteCarloCheckpoint>* mc) {
  std::string o;
  const InputVector& s = l.input_sigma;
  o += fmt::format("LinCov of grid point {} about its scenario, inputs' 1 sigma:", l.point + 1);
  for (int j = 0; j < kSensitivityInputs; ++j)
    if (s[j] > 0.0) o += fmt::format(" {} {:.3g}", sensitivity_inputs()[j].name, s[j]);
  o += "\n";
  for (std::size_t k = 0; k < l.checkpoints.size(); ++k) {
    const LinCovCheckpoint& c = l.checkpoints[k];
    o += fmt::format("\n{}\n", c.final ? fmt::format("t = {} s, the end ({} mode)", c.t, mode_name(c.mode))
                                        : fmt::format("t = {} s, the end of a {} interval", c.t, mode_name(c.mode)));
    o += fmt::format("  {:<19}{:>11}{:>11}{:>11}", "output", "nominal", "LinCov 1s", "LinCov 3s");
    if (mc != nullptr) o += fmt::format("{:>11}{:>11}{:>8}{:>7}", "MC 1s", "MC 3s", "LC/MC", "bias");
    o += "   largest shares of the variance\n";
    for (int i = 0; i < kSensitivityOutputs; ++i) {
      const bool flagged = i == 12 && !c.pointing_error_linear;
      o += fmt::format("  {:<19}{:>11.3e}{:>11.3e}{:>11.3e}", std::string(sensitivity_outputs()[i].name) + (flagged ? "*" : ""),
                       c.nominal[i], c.sigma[i], 3.0 * c.sigma[i]);
      if (mc != nullptr) {
        const double m = (*mc)[k].sigma[i];
        o += fmt::format("{:>11.3e}{:>11.3e}{:>8}{:>7}", m, 3.0 * m, m > 0.0 ? fmt::format("{:.3f}", c.sigma[i] / m) : "-",
                         m > 0.0 ? fmt::format("{:.2f}", mean_offset((*mc)[k], c, i)) : "-");
      }
      // the inputs with the three largest shares
      std::array<int, kSensitivityInputs> order{};
      for (int j = 0; j < kSensitivityInputs; ++j) order[static_cast<std::size_t>(j)] = j;
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return c.share(i, a) > c.share(i, b); });
      o += "  ";
      for (int r = 0; r < 3; ++r) {
        const int j = order[static_cast<std::size_t>(r)];
        if (c.share(i, j) >= 0.005) o += fmt::format(" {} {:.0f}%", sensitivity_inputs()[j].name, 100.0 * c.share(i, j));
      }
      o += "\n";
    }
  }
  bool any_flagged = false;
  for (const LinCovCheckpoint& c : l.checkpoints) any_flagged = any_flagged || !c.pointing_error_linear;
  if (any_flagged)
    o += "\n* not a linear output here: the pointing error is the norm of sigma_BR, whose spread across its direction is more than a "
         "tenth of its nominal size\n";
  if (mc != nullptr)
    o += fmt::format("{}MC: {} dispersed cases of this point (sample standard deviations; sigma_BN and sigma_BR in the MRP "
                     "set nearer the nominal's); 3s = 3 x 1s; bias = (MC mean - nominal) / MC 1s: within about "
                     "3/sqrt(cases) = {:.2f} for a linear output, beyond it the response's curvature\n",
                     any_flagged ? "" : "\n", spec.cases, 3.0 / std::sqrt(static_cast<double>(spec.cases)));
  return o;
}

nlohmann::ordered_json lincov_json(const SweepSpec& spec, const LinCov& l, const std::vector<MonteCarloCheckpoint>* mc) {
  nlohmann::ordered_json j;
  j["point"] = l.point + 1;
  j["cases"] = spec.cases;
  nlohmann::ordered_json in = nlohmann::ordered_json::object();
  for (int k = 0; k < kSensitivityInputs; ++k) in[std::string(sensitivity_inputs()[k].name)] = l.input_sigma[k];
  j["input_sigma"] = in;
  j["checkpoints"] = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < l.checkpoints.size(); ++k) {
    const LinCovCheckpoint& c = l.checkpoints[k];
    nlohmann::ordered_json cj;
    cj["t"] = c.t;
    cj["mode"] = std::string(mode_name(c.mode));
    cj["final"] = c.final;
    cj["pointing_error_linear"] = c.pointing_error_linear;
    nlohmann::ordered_json outs = nlohmann::ordered_json::object();
    for (int i = 0; i < kSensitivityOutputs; ++i) {
      nlohmann::ordered_json oj;
      oj["nominal"] = c.nominal[i];
      oj["lincov_sigma"] = c.sigma[i];
      oj["lincov_3sigma"] = 3.0 * c.sigma[i];
      if (mc != nullptr) {
        oj["mc_mean"] = (*mc)[k].mean[i];
        oj["mc_sigma"] = (*mc)[k].sigma[i];
        oj["mc_3sigma"] = 3.0 * (*mc)[k].sigma[i];
        if ((*mc)[k].sigma[i] > 0.0) oj["mc_mean_offset_sigmas"] = mean_offset((*mc)[k], c, i);
      }
      nlohmann::ordered_json share = nlohmann::ordered_json::object();
      for (int q = 0; q < kSensitivityInputs; ++q) share[std::string(sensitivity_inputs()[q].name)] = c.share(i, q);
      oj["variance_share"] = share;
      outs[std::string(sensitivity_outputs()[i].name)] = oj;
    }
    cj["outputs"] = outs;
    j["checkpoints"].push_back(cj);
  }
  return j;
}

}  // namespace marsatt::studies
