// Validation from a binary without the simulator: `puppetry validate` as a child, its report.json read back.
// Also how `view --method` retargets: `puppetry retarget` as a child.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "commands.h"
#include "motion/error.h"

namespace puppetry::app {

ValidateRunner g_validate_runner;

double ValidationOutcome::value(const std::string& id) const {
  for (const Entry& e : metrics) {
    if (e.id == id) return e.value;
  }
  return std::nan("");
}

int run_child(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t child = ::fork();
  if (child < 0) throw motion::Error(std::string(args[0]) + ": cannot start a process: " + std::strerror(errno));
  if (child == 0) {
    // Its summary line is the parent's to print; its errors go to the parent's stderr.
    // (Only async-signal-safe calls between fork and exec: the parent may run threads.)
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

ValidationOutcome validate_in_child(const ValidateRequest& r, const std::string& input, const std::string& out_dir) {
  const std::string puppetry = sibling_binary("puppetry");
  std::vector<std::string> args = {puppetry, "validate", input, "-o", out_dir};
  auto add = [&](const char* flag, const std::string& value) {
    if (!value.empty()) args.push_back(flag), args.push_back(value);
  };
  add("--source", r.source);
  add("--creature", r.creature);
  add("--source-creature", r.source_creature);
  add("--unit", r.frame.unit);
  add("--up", r.frame.up);
  add("--floor", r.frame.floor);
  if (r.no_sim) args.push_back("--no-sim");
  if (r.no_sheet) args.push_back("--no-sheet");
  if (r.input_canonical) args.push_back("--canonical");
  const int status = run_child(args);
  if (status == 127) throw motion::Error("validate: cannot run " + puppetry);
  if (status != kExitOk) {
    throw motion::Error("validate " + input + ": " + puppetry + " validate exited with " +
                        (status >= 0 ? std::to_string(status) : std::string("a signal")));
  }
  const std::string report = (std::filesystem::path(out_dir) / "report.json").string();
  std::ifstream in(report);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw motion::Error(report + ": " + e.what());
  }
  ValidationOutcome o;
  o.verdict = j.value("verdict", "");
  for (const auto& [id, m] : j["metrics"].items()) {
    const double value = m["value"].is_number() ? m["value"].get<double>() : std::nan("");
    o.metrics.push_back({id, m.value("verdict", "n/a"), value});
  }
  return o;
}

}  // namespace puppetry::app
