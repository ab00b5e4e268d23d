// Whole-process start-up times, paired: every round runs each command once (in an order that
// rotates from round to round), so a slow stretch of the machine lands on all of them alike.
// Prints each command's median wall time and the median of its paired difference from the
// first command (the baseline), and writes both as CSV.
//   startup_timer [--rounds N] [--csv FILE] NAME=COMMAND... (COMMAND split on spaces)
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

struct Command {
  std::string name;
  std::vector<std::string> argv;
};

double run_once(const Command& c) {
  std::vector<char*> args;
  for (const auto& a : c.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ) != 0) {
    std::fprintf(stderr, "startup_timer: cannot start %s\n", args[0]);
    std::exit(2);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const auto t1 = std::chrono::steady_clock::now();
  posix_spawn_file_actions_destroy(&actions);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "startup_timer: %s exited with status %d\n", c.name.c_str(), status);
    std::exit(2);
  }
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 31;
  std::string csv;
  std::vector<Command> commands;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--rounds" && i + 1 < argc) rounds = std::atoi(argv[++i]);
    else if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else if (a == "--help" || a == "-h") {
      std::printf("usage: startup_timer [--rounds N] [--csv FILE] NAME=COMMAND...\n"
                  "  paired whole-process wall times; the first command is the baseline\n");
      return 0;
    } else {
      const auto eq = a.find('=');
      if (eq == std::string::npos || eq == 0) {
        std::fprintf(stderr, "startup_timer: '%s' is not NAME=COMMAND\n", a.c_str());
        return 2;
      }
      Command c{a.substr(0, eq), {}};
      std::istringstream words(a.substr(eq + 1));
      for (std::string w; words >> w;) c.argv.push_back(w);
      if (c.argv.empty()) {
        std::fprintf(stderr, "startup_timer: '%s' has no command\n", a.c_str());
        return 2;
      }
      commands.push_back(c);
    }
  }
  if (commands.empty() || rounds < 1) {
    std::fprintf(stderr, "startup_timer: give --rounds N >= 1 and at least one NAME=COMMAND (try --help)\n");
    return 2;
  }
  const std::size_t n = commands.size();
  for (const auto& c : commands) run_once(c);  // warm the page cache once
  std::vector<std::vector<double>> times(n);
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t j = (k + static_cast<std::size_t>(r)) % n;
      times[j].push_back(run_once(commands[j]));
    }
  std::ostringstream out;
  out << "name,command,median_ms,median_minus_baseline_ms\n";
  std::printf("%-34s %12s %22s   (%d paired rounds)\n", "command", "median [ms]", "minus baseline [ms]", rounds);
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<double> diff(static_cast<std::size_t>(rounds));
    for (int r = 0; r < rounds; ++r) diff[r] = times[j][r] - times[0][r];
    const double m = median(times[j]), d = median(diff);
    std::string cmd;
    for (const auto& w : commands[j].argv) cmd += (cmd.empty() ? "" : " ") + w;
    std::printf("%-34s %12.2f %22.2f\n", commands[j].name.c_str(), m, d);
    out << commands[j].name << ",\"" << cmd << "\"," << m << "," << d << "\n";
  }
  if (!csv.empty()) {
    std::ofstream f(csv);
    f << out.str();
    if (!f) {
      std::fprintf(stderr, "startup_timer: cannot write %s\n", csv.c_str());
      return 2;
    }
  }
  return 0;
}
