// Where the benchmarks find the shared data: $PUPPETRY_DATA, else ../shared/data beside the repository.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>

namespace puppetry::bench {

inline std::string data_root() {
  const char* env = std::getenv("PUPPETRY_DATA");
  return env && *env ? env : std::string(PUPPETRY_SOURCE_DIR) + "/../shared/data";
}

// The path of `relative` below the data root, or "" when it is not there.
inline std::string data_file(const std::string& relative) {
  const std::string path = data_root() + "/" + relative;
  return std::filesystem::exists(path) ? path : "";
}

}  // namespace puppetry::bench
