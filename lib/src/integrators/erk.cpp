#include "marsatt/integrators/erk.hpp"


#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "marsatt/errors.hpp"
#include "marsatt_erk_tables.hpp"  // generated at build time from ARKODE (lib/tools/erk_tables.cpp)
#include "erk_step.hpp"
#include "fixed_step_impl.hpp"

namespace marsatt {

std::string_view erk_method_name(ErkMethod m) {
  switch (m) {
    case ErkMethod::dopri5: return "dopri5";
    case ErkMethod::verner6: return "verner6";
    case ErkMethod::fehlberg8: return "fehlberg8";
  }
  return "?";
}

std::optional<ErkMethod> erk_method_from_name(std::string_view name) {
  for (ErkMethod m : {ErkMethod::dopri5, ErkMethod::verner6, ErkMethod::fehlberg8})
    if (name == erk_method_name(m)) return m;
  return std::nullopt;
}

ButcherTable load_butcher_table(ErkMethod m) {
  const erk_tables::Table& B = erk_tables::kTables[static_cast<int>(m)];
  ButcherTable t;
  t.stages = B.stages;
  t.order = B.q;
  t.embedded_order = B.p;
  for (int i = 0; i < t.stages; ++i) {
    t.b[i] = B.b[i];
    t.c[i] = B.c[i];
    for (int j = 0; j < t.stages; ++j) t.A[i][j] = B.A[i][j];
  }
  // Needed stages, from the last back: a stage is needed when b uses it or a needed stage does.
  for (int i = t.stages - 1; i >= 0; --i) {
    bool used = t.b[i] != 0.0;
    for (int l = i + 1; l < t.stages; ++l) used = used || (t.needed[l] && t.A[l][i] != 0.0);
    t.needed[i] = used;
    t.needed_stages += used ? 1 : 0;
  }
  return t;
}

void ErkSettings::validate() const {
  if (!(std::isfinite(dt_s) && dt_s > 0.0))
    throw InvalidSetting("erk.dt_s", "erk step dt must be a finite number > 0, got " + std::to_string(dt_s));
}

ButcherTable scaled_by(const ButcherTable& t, double h) {
  ButcherTable s = t;
  for (int i = 0; i < t.stages; ++i) {
    s.b[i] *= h;
    s.c[i] *= h;
    for (int j = 0; j < t.stages; ++j) s.A[i][j] *= h;
  }
  return s;
}

void no_erk_kernel(int stages) { throw std::logic_error("erk: no kernel for " + std::to_string(stages) + " stages"); }

ErkIntegrator::ErkIntegrator(const RigidBody& body, const ErkSettings& settings)
    : FixedStepIntegrator(body, settings.dt_s, settings.switch_mrp),
      settings_(settings),
      table_(load_butcher_table(settings.method)) {
  settings_.validate();
}

std::vector<std::pair<std::string, std::string>> ErkIntegrator::settings() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", settings_.dt_s);
  return {{"method", std::string(erk_method_name(settings_.method))},
          {"dt_s", buf},
          {"switch_mrp", settings_.switch_mrp ? "true" : "false"}};
}

void ErkIntegrator::advance(double t_end) {
  const long long evals = table_.needed_stages;
  auto kernel = [this, evals, t_end](auto stages) {
    steps_to(t_end, evals, [this](const auto& f, double t, const State& x, double h) {
      if (h != scaled_h_) {  // the step's table, made once per step size (the last step may be clipped)
        scaled_ = scaled_by(table_, h);
        scaled_h_ = h;
      }
      return erk_step<decltype(stages)::value>(scaled_, f, t, x);
    });
  };
  switch (table_.stages) {
    case 7: kernel(std::integral_constant<int, 7>{}); break;
    case 8: kernel(std::integral_constant<int, 8>{}); break;
    case 13: kernel(std::integral_constant<int, 13>{}); break;
    default: no_erk_kernel(table_.stages);
  }
}

}  // namespace marsatt
