#pragma once
// marsatt validate, the trajectory reader: their CSV of times, sigma_BN and (optionally) omega_BN_B,
// checked against the scenario it claims to solve.
#include <map>
#include <string>
#include <vector>

#include "marsatt/studies/scenario.hpp"

namespace marsatt::studies {

/// Their trajectory: times, sigma_BN and (when they have it) omega_BN_B in rad/s.
struct Trajectory {
  std::string source;
  std::vector<double> t;
  std::vector<Vec3> sigma_BN;
  std::vector<Vec3> omega_BN_B;  ///< empty without rate columns
  std::vector<long> line;        ///< each sample's line in the file
  double quantum = 0.0;          ///< the coarsest last printed digit of sigma (for the noise floor)
};

struct ReadOptions {
  std::map<std::string, std::string> columns;  ///< marsatt's name -> theirs (t, sigma_BN_1, ..., omega_BN_B_3)
  bool rate_deg_s = false;                     ///< their rates in deg/s
};

/// Parses "--columns t=time,sigma_BN_1=s1,...": InputError naming the bad entry.
std::map<std::string, std::string> parse_column_map(const std::string& spec);

/// Reads and checks their CSV against the scenario (times inside the run, increasing, finite;
/// sigma in the short set when the scenario switches). InputError "file:line: what".
Trajectory read_trajectory(const std::string& path, const ReadOptions& options, const Scenario& scenario);

}  // namespace marsatt::studies
