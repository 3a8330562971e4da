// Running the `puppetry` binary from tests: status, stdout and stderr.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace puppetry::test {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out, err;
};

// `prefix` goes before the binary: environment settings (`env -u DISPLAY`) or a wrapper (`xvfb-run -a`).
inline Result run_with(const std::string& prefix, const std::string& args) {
  const fs::path err_file = fs::temp_directory_path() / ("puppetry_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = prefix + " " + std::string(PUPPETRY_BIN) + " " + args + " 2>" + err_file.string();
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream e(err_file);
  std::stringstream s;
  s << e.rdbuf();
  r.err = s.str();
  fs::remove(err_file);
  return r;
}

inline Result run(const std::string& args) { return run_with("", args); }

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string tmp(const std::string& name) { return (fs::temp_directory_path() / ("puppetry_cli_" + name)).string(); }

}  // namespace puppetry::test
