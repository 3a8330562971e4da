// puppetry render and view end to end: sheets, frames and reports with the body; the viewer under
// Xvfb; and what happens without a display, without OpenGL, without ffmpeg, and with bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../test_data.h"
#include "cli.h"

namespace {

using puppetry::test::Result;
using puppetry::test::run;
using puppetry::test::slurp;
using puppetry::test::run_with;
using puppetry::test::tmp;
namespace fs = std::filesystem;

// A PNG's width and height, from its header.
std::pair<int, int> png_size(const std::string& path) {
  const std::string b = slurp(path);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be32 = [&](size_t i) {
    return static_cast<int>(static_cast<uint8_t>(b[i]) << 24 | static_cast<uint8_t>(b[i + 1]) << 16 |
                            static_cast<uint8_t>(b[i + 2]) << 8 | static_cast<uint8_t>(b[i + 3]));
  };
  return {be32(16), be32(20)};
}

// Mesa's EGL finds no vendor library: as on a machine without OpenGL.
const std::string kNoOpenGl = "env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json";

// The viewer needs a display: Xvfb's when there is none. Under the sanitizers its leak check is off:
// glfwTerminate unloads Mesa's GLX driver, whose 112 bytes LeakSanitizer then cannot name (so no
// suppression can match them); the offscreen half of view/ keeps the leak check (view_tests).
std::string with_display() {
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string env = asan ? std::string("env ASAN_OPTIONS=") + asan + ":detect_leaks=0 " : "";
  if (std::getenv("DISPLAY")) return env;
  return std::system("command -v xvfb-run >/dev/null 2>&1") == 0 ? env + "xvfb-run -a -s '-screen 0 1280x800x24'" : "none";
}

TEST(CliRender, ASheetOfABuiltinGaitTheSameTwice) {
  const std::string a = tmp("sheet_a.png"), b = tmp("sheet_b.png");
  const Result r = run("render builtin:dog-walk --sheet 6 --columns 3 --size 160x120 -o " + a);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(png_size(a), std::make_pair(3 * 160 + 2 * 2, 2 * 120 + 2));
  ASSERT_EQ(run("render builtin:dog-walk --sheet 6 --columns 3 --size 160x120 -o " + b).status, 0);
  EXPECT_EQ(slurp(a), slurp(b)) << "same inputs and size, same bytes";
  fs::remove(a), fs::remove(b);
}

TEST(CliRender, RetargetsFirstWithAMethodAndShowsTheSourceBeside) {
  const std::string out = tmp("method.png");
  const Result r = run("render builtin:human-walk --creature dog --method gait --sheet 2 --size 160x120 -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(png_size(out), std::make_pair(2 * 160 + 2, 120));
  const Result bad = run("render builtin:human-walk --method gait -o " + out);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--creature"), std::string::npos) << bad.err;
  fs::remove(out);
}

TEST(CliRender, EveryFrameToAFolder) {
  const std::string dir = tmp("frames") + "/";
  fs::remove_all(dir);
  const Result r = run("render builtin:hexapod-tripod --end 0.5 --fps 10 --size 96x64 --camera side --show all -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".png" && png_size(e.path().string()).first == 96;
  EXPECT_EQ(files, 5);
  fs::remove_all(dir);
}

TEST(CliRender, AnMp4NeedsFfmpeg) {
  const std::string out = tmp("clip.mp4");
  fs::remove(out);
  const Result r = run("render builtin:dog-walk --end 0.5 --size 64x48 -o " + out);
  if (std::system("command -v ffmpeg >/dev/null 2>&1") == 0) {
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_GT(fs::file_size(out), 100u);
  } else {
    EXPECT_EQ(r.status, 3) << r.err;
    EXPECT_NE(r.err.find("ffmpeg"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "nothing half-written";
  }
  fs::remove(out);
}

TEST(CliRender, BadInputSaysWhatIsWrong) {
  const std::string out = tmp("bad.png");
  const std::pair<std::string, std::string> cases[] = {
      {"render " + puppetry::test::fixture("malformed/missing_brace.bvh") + " -o " + out, "missing_brace.bvh"},
      {"render builtin:dog-walk --size 10x10 -o " + out, "--size"},
      {"render builtin:dog-walk -o " + tmp("bad.gif"), "-o"},
      {"render builtin:dog-walk --at 60 -o " + out, "--at"},
      {"render builtin:dog-walk --rollout search -o " + out, "--rollout search"},
      {"render builtin:dog-walk --show wings -o " + out, "wings"},
  };
  for (const auto& [args, named] : cases) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(out)) << "nothing written";
}

TEST(CliRender, AClipWithNoBodyToBuild) {
  REQUIRE_SHARED_DATA();
  const Result r = run("render " + puppetry::test::shared_file("mesh2motion-cc0/bvh/snake_Side_winding.bvh") + " -o " + tmp("snake.png"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no feet"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp("snake.png")));
}

TEST(CliRender, WithoutOpenGlRenderSaysSoAndValidateStillReports) {
  Result r = run_with(kNoOpenGl, "render builtin:dog-walk -o " + tmp("nogl.png"));
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("no OpenGL"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp("nogl.png")));
  const std::string dir = tmp("nogl_report");
  fs::remove_all(dir);
  r = run_with(kNoOpenGl, "validate builtin:dog-walk --no-sim -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(dir + "/report.html").find("No contact sheet: no OpenGL"), std::string::npos);
  EXPECT_NE(slurp(dir + "/report.json").find("contact_sheet_missing"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/sheet.png"));
  fs::remove_all(dir);
}

TEST(CliRender, AReportShowsTheBody) {
  const std::string dir = tmp("sheet_report");
  fs::remove_all(dir);
  const Result r = run("validate builtin:human-walk --source builtin:dog-walk -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = slurp(dir + "/report.html");
  EXPECT_NE(html.find("<h2>The body</h2>"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,"), std::string::npos) << "the sheet inside the page, one file";
  EXPECT_NE(html.find("the source in green beside it"), std::string::npos);
  // Plain tracking drops the human's walk; the sheet shows the rollout the verdict judged.
  EXPECT_NE(html.find("with predictive sampling's corrections; plain tracking fell at"), std::string::npos);
  EXPECT_EQ(png_size(dir + "/sheet.png"), std::make_pair(4 * 320 + 3 * 2, 2 * 240 + 2));
  fs::remove_all(dir);
}

TEST(CliView, PlaysABuiltinGaitUnderXvfb) {
  const std::string display = with_display();
  if (display == "none") {
    if (std::getenv("CI")) FAIL() << "CI has xvfb-run";
    GTEST_SKIP() << "no display and no xvfb-run";
  }
  const std::string shot = tmp("view.png");
  const Result r = run_with(display, "view builtin:dog-walk --frames 120 --quit --size 640x360 --show all --screenshot " + shot);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("view: 120 frames"), std::string::npos) << r.err;
  EXPECT_EQ(png_size(shot), std::make_pair(640, 360));
  fs::remove(shot);
}

TEST(CliView, PlaysARealClipBesideItsSourceUnderXvfb) {
  REQUIRE_SHARED_DATA();
  const std::string display = with_display();
  if (display == "none") {
    if (std::getenv("CI")) FAIL() << "CI has xvfb-run";
    GTEST_SKIP() << "no display and no xvfb-run";
  }
  const Result r = run_with(display, "view " + puppetry::test::shared_file("mann-dog/bvh/D1_047z_KAN01_004.bvh") +
                                         " --source " + puppetry::test::shared_file("cmu-cgspeed-mb/07_04.bvh") +
                                         " --frames 120 --quit --size 640x360");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("view: 120 frames"), std::string::npos) << r.err;
}

TEST(CliView, WithoutADisplaySaysSo) {
  const Result r = run_with("env -u DISPLAY -u WAYLAND_DISPLAY", "view builtin:dog-walk --frames 5 --quit");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
}

}  // namespace
