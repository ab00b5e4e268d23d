#pragma once
// erk: a native fixed-step explicit Runge-Kutta engine over the one right-hand side, on
// SUNDIALS' Butcher tables (the coefficients are generated from ARKODE at build time, never
// typed by hand).
#include <array>
#include <optional>
#include <string_view>

#include "marsatt/integrators/fixed_step.hpp"

namespace marsatt {

/// The high-order explicit tables that erk and arkode share.
enum class ErkMethod {
  dopri5,     ///< ARKODE_DORMAND_PRINCE_7_4_5: 7 stages (6 used at a fixed step), order 5
  verner6,    ///< ARKODE_VERNER_8_5_6: 8 stages, order 6
  fehlberg8,  ///< ARKODE_FEHLBERG_13_7_8: 13 stages, order 8
};
std::string_view erk_method_name(ErkMethod m);
std::optional<ErkMethod> erk_method_from_name(std::string_view name);

/// A Butcher table, copied out of SUNDIALS into fixed-size storage.
struct ButcherTable {
  static constexpr int kMaxStages = 13;
  int stages = 0;
  int order = 0;           ///< of the propagated solution b
  int embedded_order = 0;  ///< of the embedding d (used by arkode's error control only)
  std::array<std::array<double, kMaxStages>, kMaxStages> A{};
  std::array<double, kMaxStages> b{}, c{};
  /// Stages a fixed step needs: those with b_i != 0 and those a needed stage uses (a FSAL
  /// stage that only serves the error estimate is skipped).
  std::array<bool, kMaxStages> needed{};
  int needed_stages = 0;
};
/// The table of ARKodeButcherTable_LoadERK, to the bit: generated from it at build time
/// (lib/tools/erk_tables.cpp), so that a build without SUNDIALS has it too.
ButcherTable load_butcher_table(ErkMethod m);

struct ErkSettings {
  ErkMethod method = ErkMethod::verner6;
  double dt_s = 1.0;       ///< step h [s], > 0; must divide the control period
  bool switch_mrp = true;  ///< switch sigma to its shadow set after a full step when |sigma| > 1
  void validate() const;   ///< throws InvalidSetting naming the bad setting
};

/// Fixed-step explicit RK with RK4's conventions (FixedStepIntegrator). Allocation-free: the
/// stages live in fixed-size Eigen vectors.
class ErkIntegrator final : public FixedStepIntegrator {
 public:
  ErkIntegrator(const RigidBody& body, const ErkSettings& settings);

  std::string name() const override { return "erk"; }
  std::vector<std::pair<std::string, std::string>> settings() const override;
  double required_step_s() const override { return settings_.dt_s; }
  void advance(double t_end) override;

  const ButcherTable& table() const { return table_; }

 private:
  ErkSettings settings_;
  ButcherTable table_;
  ButcherTable scaled_;     // table_ with A, b, c times the step scaled_h_
  double scaled_h_ = 0.0;
};

}  // namespace marsatt
