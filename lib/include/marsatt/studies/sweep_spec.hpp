#pragma once
// marsatt sweep, the spec and its laws: many runs from one file (a scenario plus [sweep]),
// dispersed and gridded. Case i's inputs depend only on (seed, i).
#include <cstdint>
#include <string>
#include <vector>

#include "marsatt/studies/scenario.hpp"

namespace marsatt::studies {

/// A scalar or per-axis dispersion: normal (width = standard deviation) or uniform (width =
/// half-width around the scenario's value).
struct Law {
  enum class Kind { none, normal, uniform };
  Kind kind = Kind::none;
  Vec3 width = Vec3::Zero();
  bool active() const { return kind != Kind::none; }
};

struct Dispersion {
  bool sigma_BN0_uniform = false;      ///< a uniformly random initial attitude
  double sigma_BN0_sigma_deg = 0.0;    ///< else a normal rotation (per axis) about the scenario's
  Law omega_deg_s;                     ///< initial rate, per axis [deg/s]
  Law inertia_rel;                     ///< each principal moment times (1 + draw)
  double inertia_misalignment_sigma_deg = 0.0;  ///< principal axes turned by a normal rotation
  Law gains_rel;                       ///< K and P each times (1 + draw)
  std::vector<double> control_periods_s;  ///< one of these, uniformly (empty: the scenario's)
};

struct GridAxis {
  std::string key;                  ///< "section.key"
  std::vector<std::string> labels;  ///< each value as text (a string as written, a number as its shortest round-trip decimal: 1.0 is "1"), for the CSV and the summary
};

struct SweepSpec {
  std::string source;
  std::string text;  ///< the spec file as read (for the outputs' provenance)
  long long cases = 100;  ///< dispersed cases per grid point
  std::uint64_t seed = 1;
  Dispersion dispersion;
  std::vector<GridAxis> grid;                  ///< file order; the last key varies fastest
  std::vector<Scenario> points;                ///< one scenario per grid point, validated
  std::vector<std::vector<std::string>> point_labels;  ///< the grid values of each point
  long long total_cases() const { return static_cast<long long>(points.size()) * cases; }
};

/// Loads and checks a spec; every error is one InputError line naming the key.
SweepSpec load_sweep(const std::string& path);
SweepSpec parse_sweep(const std::string& text, const std::string& name);
/// A commented example spec (`marsatt sweep --example`); it parses.
std::string example_sweep();

/// A case named on the command line (`--case`): "I", its 0-based index (its CSV row: (grid point -
/// 1) x cases + case), or "G:C", grid point G (1-based) and case C (0-based). InputError if not.
long long case_index(const SweepSpec& spec, const std::string& text);

/// The scenario of case `index` with its dispersion applied, and what it drew.
Scenario dispersed_scenario(const SweepSpec& spec, long long index);
}  // namespace marsatt::studies
