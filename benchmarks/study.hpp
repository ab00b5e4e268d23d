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
#include "output.hpp"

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

inline void write(const Args& a, const std::string& name, const std::string& text) {
  app::write_file_atomically(a.out_dir + "/" + name, text);
  std::fprintf(stderr, "  wrote %s/%s\n", a.out_dir.c_str(), name.c_str());
}

inline void plot(const Args& a, const std::string& name, const std::string& script) {
  app::run_gnuplot(script, a.out_dir + "/" + name);
  std::fprintf(stderr, "  wrote %s/%s\n", a.out_dir.c_str(), name.c_str());
}

// Shortest round-trip text of a double.
inline std::string g(double v) { return fmt::format("{}", v); }

/// One integrator setting of a sweep: the configuration and its swept value (dt or rtol).
struct SweepPoint {
  IntegratorConfig ic;
  double setting;
};

/// RK4 at each dt, then CVODE (defaults otherwise) at each rtol.
inline std::vector<SweepPoint> sweep(const std::vector<double>& dts, const std::vector<double>& rtols) {
  std::vector<SweepPoint> v;
  for (double dt : dts) {
    IntegratorConfig ic;
    ic.rk4.dt_s = dt;
    v.push_back({ic, dt});
  }
  for (double rtol : rtols) {
    IntegratorConfig ic;
    ic.kind = IntegratorKind::cvode;
    ic.cvode.rtol = rtol;
    v.push_back({ic, rtol});
  }
  return v;
}

/// "dt = 1 s" or "rtol = 1e-10", for tables.
inline std::string setting_label(IntegratorKind kind, double setting) {
  return kind == IntegratorKind::rk4 ? fmt::format("dt = {} s", setting) : fmt::format("rtol = {}", setting);
}

}  // namespace marsatt::study
