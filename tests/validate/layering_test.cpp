// The libraries' dependencies point one way: checked on the sources, and on what puppetry-ae links.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;

// Folder → the folders its files may include from (besides itself).
const std::map<std::string, std::set<std::string>> kAllowed = {
    {"motion", {}},
    {"models", {"motion"}},
    {"sim", {"motion", "models"}},
    {"metrics", {"motion"}},
    {"transfer", {"motion", "models", "metrics"}},
    {"validate", {"motion", "models", "sim", "metrics", "transfer"}},
    {"retarget", {"motion", "models", "metrics", "transfer"}},
    {"view", {"motion", "models", "sim", "metrics", "transfer", "validate"}},
    {"synth", {"motion", "models", "metrics", "transfer"}},
};

TEST(Layering, EachLibraryIncludesOnlyTheOnesBelowIt) {
  const std::regex include("#include \"([a-z_]+)/[^\"]+\"");
  int files = 0;
  for (const auto& [folder, allowed] : kAllowed) {
    for (const auto& e : fs::directory_iterator(fs::path(PUPPETRY_SOURCE_DIR) / folder)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".h" && ext != ".cpp") continue;
      ++files;
      std::ifstream in(e.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        const std::string to = m[1];
        if (to == folder || !kAllowed.count(to)) continue;
        EXPECT_TRUE(allowed.count(to)) << e.path().string() << ":" << n << " includes " << to << "/";
      }
    }
  }
  EXPECT_GT(files, 50);
}

// OpenGL, EGL and the window system stay in view/: the simulator and the validation run headless.
TEST(Layering, OnlyTheViewTouchesOpenGl) {
  const std::regex gl("#include <(GL|EGL|GLFW|imgui)[/.]");
  for (const std::string folder : {"motion", "models", "sim", "metrics", "transfer", "validate", "retarget", "synth"}) {
    for (const auto& e : fs::directory_iterator(fs::path(PUPPETRY_SOURCE_DIR) / folder)) {
      std::ifstream in(e.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) EXPECT_FALSE(std::regex_search(line, gl)) << e.path().string() << ":" << n;
    }
  }
  // … and the window system stays out of the offscreen half of view/.
  for (const auto& e : fs::directory_iterator(fs::path(PUPPETRY_SOURCE_DIR) / "view")) {
    if (e.path().stem() == "viewer") continue;
    std::ifstream in(e.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) EXPECT_EQ(line.find("GLFW/"), std::string::npos) << e.path().string() << ":" << n;
  }
}

#ifdef PUPPETRY_AE_BIN
// The autoencoder binary validates through `puppetry validate`: it does not load MuJoCo.
TEST(Layering, TheAutoencoderBinaryDoesNotLinkMujoco) {
  FILE* pipe = popen((std::string("ldd '") + PUPPETRY_AE_BIN + "' 2>&1").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  pclose(pipe);
  ASSERT_NE(out.find("libc.so"), std::string::npos) << out;  // ldd ran
  EXPECT_EQ(out.find("mujoco"), std::string::npos) << out;
  EXPECT_EQ(out.find("libpuppetry_sim"), std::string::npos) << out;
}
#endif

}  // namespace
