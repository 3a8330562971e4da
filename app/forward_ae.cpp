#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "commands.h"
#include "transfer/retarget.h"

namespace puppetry::app {

namespace {
const char* const kAutoencoderCommands[][2] = {
    {"train-ae", "Train a species' skeleton-aware autoencoder on its BVH clips"},
    {"reconstruct", "Encode and decode a clip with a species' autoencoder"},
    {"eval-ae", "Reconstruction errors of a species' autoencoder on clips"},
    {"train-transfer", "Train a latent transfer model between two species' autoencoders"},
};
}  // namespace

void add_autoencoder_forwarders(CLI::App& app) {
  for (const auto& c : kAutoencoderCommands) app.add_subcommand(c[0], std::string(c[1]) + " (see puppetry " + c[0] + " --help)");
}

bool is_autoencoder_command(const std::string& name) {
  for (const auto& c : kAutoencoderCommands)
    if (name == c[0]) return true;
  return false;
}

bool needs_autoencoder_binary(int argc, char** argv) {
  if (argc < 2) return false;
  if (is_autoencoder_command(argv[1])) return true;
  const std::string command = argv[1];
  if (command != "retarget" && command != "eval-retarget") return false;
  auto neural = [](const std::string& list) {
    for (const std::string& name : transfer::neural_method_names()) {
      size_t at = 0;
      while ((at = list.find(name, at)) != std::string::npos) {
        const size_t end = at + name.size();
        if ((at == 0 || list[at - 1] == ',') && (end == list.size() || list[end] == ',')) return true;
        at = end;
      }
    }
    return false;
  };
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--stream") return true;
    for (const std::string flag : {"--method", "--methods"}) {
      if (a == flag && i + 1 < argc && neural(argv[i + 1])) return true;
      if (a.rfind(flag + "=", 0) == 0 && neural(a.substr(flag.size() + 1))) return true;
    }
  }
  return false;
}

std::string sibling_binary(const std::string& name, const char* argv0) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path(argv0).parent_path() : self.parent_path()) / name;
}

int run_autoencoder_binary(int argc, char** argv) {
  const std::string helper = sibling_binary("puppetry-ae", argv[0]);
  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  ::execv(helper.c_str(), args.data());
  std::fprintf(stderr, "puppetry: cannot run %s: %s\n", helper.c_str(), std::strerror(errno));
  return kExitFailure;
}

}  // namespace puppetry::app
