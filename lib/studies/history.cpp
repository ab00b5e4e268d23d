#include "marsatt/studies/history.hpp"

#include <fmt/format.h>

#include <iterator>

#include "marsatt/kinematics.hpp"

namespace marsatt::studies {

std::string history_csv_header() {
  return "t,mode,sigma_BN_1,sigma_BN_2,sigma_BN_3,omega_BN_B_1,omega_BN_B_2,omega_BN_B_3,"
         "sigma_BR_1,sigma_BR_2,sigma_BR_3,omega_BR_B_1,omega_BR_B_2,omega_BR_B_3,"
         "u_B_1,u_B_2,u_B_3,H_N_1,H_N_2,H_N_3,T,pointing_error_deg,"
         "sigma_RN_1,sigma_RN_2,sigma_RN_3,omega_RN_N_1,omega_RN_N_2,omega_RN_N_3\n";
}

void append_history_row(std::string& out, const Sample& s) {
  auto it = std::back_inserter(out);
  fmt::format_to(it, "{},{}", s.t, mode_name(s.mode));
  for (int i = 0; i < 6; ++i) fmt::format_to(it, ",{}", s.x[i]);
  for (int i = 0; i < 3; ++i) fmt::format_to(it, ",{}", s.error.sigma_BR[i]);
  for (int i = 0; i < 3; ++i) fmt::format_to(it, ",{}", s.error.omega_BR_B[i]);
  for (int i = 0; i < 3; ++i) fmt::format_to(it, ",{}", s.u_B[i]);
  for (int i = 0; i < 3; ++i) fmt::format_to(it, ",{}", s.H_N[i]);
  fmt::format_to(it, ",{},{}", s.T, s.pointing_error_deg);
  const Vec3 sigma_RN = dcm_to_mrp(s.ref.dcm_RN);  // the short set; |sigma| = 1 for the sun frame
  for (int i = 0; i < 3; ++i) fmt::format_to(it, ",{}", sigma_RN[i]);
  for (int i = 0; i < 3; ++i) fmt::format_to(it, ",{}", s.ref.omega_RN_N[i]);
  out += '\n';
}

}  // namespace marsatt::studies
