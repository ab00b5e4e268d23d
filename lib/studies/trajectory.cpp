// marsatt validate, the trajectory reader: their CSV, its columns mapped, every sample checked.
#include "marsatt/studies/trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace marsatt::studies {

namespace {

const char* const kColumns[] = {"t", "sigma_BN_1", "sigma_BN_2", "sigma_BN_3", "omega_BN_B_1", "omega_BN_B_2", "omega_BN_B_3"};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\"");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\"");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) f.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

// The value of the last printed digit of a number as written ("0.123456789012" -> 1e-12).
double last_digit(const std::string& text) {
  const auto e = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, e);
  const int exponent = e == std::string::npos ? 0 : std::atoi(text.c_str() + e + 1);
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return std::pow(10.0, exponent - decimals);
}

}  // namespace

std::map<std::string, std::string> parse_column_map(const std::string& spec) {
  std::map<std::string, std::string> m;
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto eq = item.find('=');
    const std::string key = trim(item.substr(0, eq));
    if (eq == std::string::npos || trim(item.substr(eq + 1)).empty())
      throw InputError("--columns: \"" + item + "\" is not NAME=THEIRS (for example t=time,sigma_BN_1=s1)");
    if (std::find(std::begin(kColumns), std::end(kColumns), key) == std::end(kColumns))
      throw InputError("--columns: \"" + key + "\" is not one of t, sigma_BN_1..3, omega_BN_B_1..3");
    m[key] = trim(item.substr(eq + 1));
  }
  return m;
}

Trajectory read_trajectory(const std::string& path, const ReadOptions& o, const Scenario& scenario) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the trajectory file");
  Trajectory tr;
  tr.source = path;
  std::string line;
  long n = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++n;
    if (!trim(line).empty() && trim(line)[0] != '#') header = split(line);
  }
  if (header.empty()) throw InputError(path + ": empty file (expected a header line and samples)");
  auto column = [&](const char* name, bool required) -> int {
    const auto m = o.columns.find(name);
    const std::string want = m != o.columns.end() ? m->second : name;
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == want) return static_cast<int>(i);
    if (required)
      throw InputError(fmt::format("{}:{}: no column \"{}\"{} (the header has: {}; map names with --columns)", path, n,
                                   want, m != o.columns.end() ? std::string(" for ") + name : "",
                                   fmt::join(header, ", ")));
    return -1;
  };
  int ci[7];
  for (int k = 0; k < 4; ++k) ci[k] = column(kColumns[k], true);
  for (int k = 4; k < 7; ++k) ci[k] = column(kColumns[k], false);
  const bool any_rate = ci[4] >= 0 || ci[5] >= 0 || ci[6] >= 0;
  if (any_rate)
    for (int k = 4; k < 7; ++k) (void)column(kColumns[k], true);  // all three or none
  const SimulationConfig cfg = scenario.simulation();
  const double scale = o.rate_deg_s ? kPi / 180.0 : 1.0;
  std::vector<double> digits;  // the last printed digit of each sigma value
  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> f = split(line);
    double v[7] = {};
    for (int k = 0; k < (any_rate ? 7 : 4); ++k) {
      const auto c = static_cast<std::size_t>(ci[k]);
      if (c >= f.size()) throw InputError(fmt::format("{}:{}: the row has {} fields, the header {}", path, n, f.size(), header.size()));
      char* end = nullptr;
      v[k] = std::strtod(f[c].c_str(), &end);
      if (f[c].empty() || end == nullptr || *end != '\0')
        throw InputError(fmt::format("{}:{}: {} = \"{}\" is not a number", path, n, header[c], f[c]));
      if (!std::isfinite(v[k])) throw InputError(fmt::format("{}:{}: {} = {} is not finite", path, n, header[c], f[c]));
      if (k >= 1 && k <= 3) digits.push_back(last_digit(f[c]));
    }
    const double t = v[0];
    if (t < -1e-9 || t > cfg.final_time_s * (1.0 + 1e-12) + 1e-9)
      throw InputError(fmt::format("{}:{}: t = {} s is outside the run (0 to {} s)", path, n, t, cfg.final_time_s));
    if (!tr.t.empty() && !(t > tr.t.back()))
      throw InputError(fmt::format("{}:{}: t = {} s does not come after the previous sample's {} s", path, n, t, tr.t.back()));
    const Vec3 sigma(v[1], v[2], v[3]);  // either set: an attitude (validate finds which set they hold)
    tr.t.push_back(std::max(t, 0.0));
    tr.sigma_BN.push_back(sigma);
    if (any_rate) tr.omega_BN_B.push_back(Vec3(v[4], v[5], v[6]) * scale);
    tr.line.push_back(n);
  }
  if (tr.t.empty()) throw InputError(path + ": no samples after the header");
  // The typical printed precision: the median, since 0.5 printed as the shortest round trip is
  // exact, not +-0.05 (fixed-decimal output gives every value the same last digit).
  std::nth_element(digits.begin(), digits.begin() + static_cast<long>(digits.size() / 2), digits.end());
  tr.quantum = digits[digits.size() / 2];
  return tr;
}

}  // namespace marsatt::studies
