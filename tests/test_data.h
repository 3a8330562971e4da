// Where tests find data: the repo's own fixtures, and the shared mocap (never copied into the repo).
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace puppetry::test {

inline std::string fixture(const std::string& name) { return std::string(PUPPETRY_TEST_DATA) + "/" + name; }

// $PUPPETRY_DATA, else ../shared/data beside the repo; "" when absent.
inline std::string shared_data_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("PUPPETRY_DATA"); env && *env) return fs::is_directory(env) ? env : "";
  const fs::path p = fs::path(PUPPETRY_SOURCE_DIR) / ".." / "shared" / "data";
  return fs::is_directory(p) ? fs::canonical(p).string() : "";
}

// All .bvh files below the shared data folder (or one of its subfolders), sorted.
inline std::vector<std::string> shared_bvh_files(const std::string& sub = "") {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  const std::string root = shared_data_dir();
  if (root.empty() || !fs::is_directory(root + "/" + sub)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root + "/" + sub))
    if (e.is_regular_file() && e.path().extension() == ".bvh") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

inline std::string shared_file(const std::string& relative) { return shared_data_dir() + "/" + relative; }

}  // namespace puppetry::test

// Real-data tests skip only on a developer machine without ../shared; under CI they must run.
#define REQUIRE_SHARED_DATA()                                                           \
  do {                                                                                  \
    if (puppetry::test::shared_data_dir().empty()) {                                    \
      if (std::getenv("CI")) FAIL() << "shared data folder missing under CI";           \
      GTEST_SKIP() << "no ../shared/data and no $PUPPETRY_DATA";                        \
    }                                                                                   \
  } while (0)
