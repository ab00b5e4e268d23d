#pragma once
// Shared plumbing of the study programs: arguments, progress, CSV/PNG/Markdown output, and the
// machine and build they ran on.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "marsatt/integrators.hpp"

namespace marsatt::study {

struct Args {
  std::string out_dir = "docs/results";
  bool quick = false;  ///< short horizons and sparse sweeps, for CTest
};

inline Args parse_args(int argc, char** argv, const char* what) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--quick") a.quick = true;
    else if (s == "--out" && i + 1 < argc) a.out_dir = argv[++i];
    else if (s == "--help" || s == "-h") {
      std::printf("%s\nusage: %s [--out DIR] [--quick]\n  --out DIR  where the CSV, PNG and .md go (default docs/results)\n"
                  "  --quick    short horizons and sparse sweeps (seconds; used by CTest)\n", what, argv[0]);
      std::exit(0);
    } else {
      std::fprintf(stderr, "%s: unknown argument '%s' (try --help)\n", argv[0], s.c_str());
      std::exit(2);
    }
  }
  return a;
}

inline std::string machine() {
  std::string cpu = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
#ifdef MARSATT_BUILD_TYPE
  const char* build = MARSATT_BUILD_TYPE;
#else
  const char* build = "unknown";
#endif
  return fmt::format("{}, {} cores, host {}, {} build", cpu, sysconf(_SC_NPROCESSORS_ONLN), host, build);
}

inline void progress(const std::string& msg) { std::fprintf(stderr, "  %s\n", msg.c_str()); }

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A name for gnuplot, in single quotes (a quote inside doubled).
inline std::string quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// Moves a finished temporary into place, or stops the study with the reason.
inline void commit(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write it");
  }
}

/// Writes out_dir/name whole (through a temporary beside it), so no half-written file is left.
inline void write(const Args& a, const std::string& name, const std::string& text) {
  const std::string path = a.out_dir + "/" + name, tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(path + ": cannot write it");
  }
  commit(tmp, path);
  std::fprintf(stderr, "  wrote %s\n", path.c_str());
}

/// Draws out_dir/name with gnuplot; the script names its output @OUT@.
inline void plot(const Args& a, const std::string& name, std::string script) {
  const std::string path = a.out_dir + "/" + name, tmp = path + ".tmp";
  for (std::size_t p; (p = script.find("@OUT@")) != std::string::npos;) script.replace(p, 5, quoted(tmp));
  std::FILE* gp = ::popen("gnuplot", "w");
  if (gp == nullptr) throw std::runtime_error(path + ": cannot start gnuplot (apt-get install gnuplot-nox)");
  std::fwrite(script.data(), 1, script.size(), gp);
  if (::pclose(gp) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": gnuplot failed to draw it");
  }
  commit(tmp, path);
  std::fprintf(stderr, "  wrote %s\n", path.c_str());
}

// Shortest round-trip text of a double.
inline std::string g(double v) { return fmt::format("{}", v); }

/// The physics a study's numbers must show (convergence orders, known error levels). Each
/// failed expectation prints one line; main returns exit_code(), so the quick runs under
/// CTest fail when the physics breaks, not only when the program crashes.
class Checks {
 public:
  void expect(bool ok, const std::string& what) {
    std::fprintf(stderr, "  check %s: %s\n", ok ? "ok" : "FAILED", what.c_str());
    failed_ += ok ? 0 : 1;
  }
  /// lo <= value <= hi, described with the value.
  void within(double value, double lo, double hi, const std::string& what) {
    expect(value >= lo && value <= hi, fmt::format("{} = {:.4g}, expected in [{:.3g}, {:.3g}]", what, value, lo, hi));
  }
  int exit_code() const { return failed_ == 0 ? 0 : 1; }

 private:
  int failed_ = 0;
};

/// One integrator setting of a sweep: the configuration and its swept value (dt or rtol).
struct SweepPoint {
  IntegratorConfig ic;
  double setting;
};

/// The configuration of one integrator and method ("" for rk4 and the default) at a swept
/// setting: the step dt for rk4 and erk, rtol for cvode and arkode (their defaults otherwise).
inline IntegratorConfig make_config(IntegratorKind kind, const std::string& method, double setting) {
  IntegratorConfig c;
  c.kind = kind;
  switch (kind) {
    case IntegratorKind::rk4: c.rk4.dt_s = setting; break;
    case IntegratorKind::erk:
      if (!method.empty()) c.erk.method = *erk_method_from_name(method);
      c.erk.dt_s = setting;
      break;
    case IntegratorKind::cvode:
      if (!method.empty()) c.cvode.method = *method_from_name(method);
      c.cvode.rtol = setting;
      break;
    case IntegratorKind::arkode:
      if (!method.empty()) c.arkode.method = *erk_method_from_name(method);
      c.arkode.rtol = setting;
      break;
    case IntegratorKind::splitting:
      if (!method.empty()) c.splitting.method = *splitting_method_from_name(method);
      c.splitting.dt_s = setting;
      break;
  }
  return c;
}

/// A series of a study: one integrator and method over its settings.
struct Series {
  IntegratorKind kind;
  std::string method;  // "" for rk4
  std::vector<double> settings;
};

inline std::vector<SweepPoint> sweep(const std::vector<Series>& series) {
  std::vector<SweepPoint> v;
  for (const Series& s : series)
    for (double x : s.settings) v.push_back({make_config(s.kind, s.method, x), x});
  return v;
}

/// "rk4", "erk verner6", "cvode adams": the series a configuration belongs to, for legends.
inline std::string series_name(const IntegratorConfig& ic) {
  const std::string m = ic.method();
  return std::string(integrator_name(ic.kind)) + (m.empty() ? "" : " " + m);
}

/// "dt = 1 s" or "rtol = 1e-10", for tables.
inline std::string setting_label(const IntegratorConfig& ic, double setting) {
  return is_fixed_step(ic.kind) ? fmt::format("dt = {} s", setting) : fmt::format("rtol = {}", setting);
}

/// The wall time of fn(): the fastest of `repeats` runs (a run of a millisecond is noisy).
template <class F>
double best_wall_s(int repeats, F&& fn) {
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

/// gnuplot: one `plot` clause per series of the CSV at `path`, whose columns kind_col and
/// kind_col + 1 are the integrator and method; x and y are column expressions ("$5", "4"); an
/// extra filter on top ("strcol(1) eq 'mission'").
inline std::string plot_series(const std::string& path, const std::vector<Series>& series, const std::string& x,
                               const std::string& y, const std::string& filter = "1", int kind_col = 1) {
  std::string out;
  const char* points[] = {"7", "5", "9", "11", "13", "4", "6", "8", "10", "12"};
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const std::string kind(integrator_name(s.kind));
    const std::string title = s.method.empty() ? kind : kind + " " + s.method;
    out += fmt::format("{}{} skip 1 u (strcol({}) eq '{}' && strcol({}) eq '{}' && {} ? {} : 1/0):{} w lp pt {} t '{}'",
                       i ? ", " : "", i ? "''" : quoted(path), kind_col, kind, kind_col + 1, s.method,
                       filter, x, y, points[i % 10], title);
  }
  return out;
}

}  // namespace marsatt::study
