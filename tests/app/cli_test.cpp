// End to end: the `puppetry` binary, its outputs and its exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../reference_fk.h"
#include "../test_data.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string out, err;
};

Result run(const std::string& args) {
  const fs::path err_file = fs::temp_directory_path() / ("puppetry_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(PUPPETRY_BIN) + " " + args + " 2>" + err_file.string();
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

std::string tmp(const std::string& name) { return (fs::temp_directory_path() / ("puppetry_cli_" + name)).string(); }

// The JSON number after "key": in `text` (info --json output); enough for two fields.
double json_number(const std::string& text, const std::string& key) {
  const size_t at = text.find("\"" + key + "\":");
  EXPECT_NE(at, std::string::npos) << key;
  return std::stod(text.substr(at + key.size() + 3));
}

}  // namespace

TEST(Cli, InfoOnTheBuiltInSample) {
  const Result r = run("info builtin:walk");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("22 joints"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LeftToe"), std::string::npos);
  EXPECT_NE(r.out.find("duty factor"), std::string::npos);
}

TEST(Cli, HelpOnEverySubcommandAndExitCodes) {
  for (const char* sub : {"", "info ", "convert "}) {
    const Result r = run(std::string(sub) + "--help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("frobnicate").status, 2);
  EXPECT_EQ(run("convert builtin:walk").status, 2);                        // no -o
  EXPECT_EQ(run("convert builtin:walk -o " + tmp("x.txt")).status, 2);     // unknown output kind
  EXPECT_EQ(run("convert builtin:walk -o " + tmp("x.bvh") + " --fps -3").status, 2);
  EXPECT_EQ(run("convert builtin:walk -o " + tmp("x.bvh") + " --crop 5:2").status, 2);
  EXPECT_EQ(run("convert builtin:walk -o " + tmp("x.bvh") + " --crop a:b").status, 2);
  EXPECT_EQ(run("info --unit furlong builtin:walk").status, 2);
  EXPECT_EQ(run("info builtin:nothing").status, 2);
  const Result missing = run("info /nonexistent.bvh");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/nonexistent.bvh"), std::string::npos);
  // Unwritable output: runtime failure, no partial file.
  EXPECT_EQ(run("convert builtin:walk -o /nonexistent-dir/x.bvh").status, 1);
}

TEST(Cli, MalformedCorpusExitsTwoWithFileAndLine) {
  for (const auto& e : fs::directory_iterator(puppetry::test::fixture("malformed"))) {
    const Result r = run("info " + e.path().string());
    EXPECT_EQ(r.status, 2) << e.path();
    EXPECT_NE(r.err.find(e.path().string() + ":"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    const std::string out = tmp("malformed.bvh");
    fs::remove(out);
    EXPECT_EQ(run("convert " + e.path().string() + " -o " + out).status, 2);
    EXPECT_FALSE(fs::exists(out)) << "half-written output";
  }
}

TEST(Cli, ConvertEditsAndWritesBvh) {
  const std::string out = tmp("edited.bvh");
  const Result r = run("convert builtin:walk -o " + out + " --fps 30 --mirror --rotate 90 --crop 10:130 --remove-joints LeftToeBase,RightToeBase");
  ASSERT_EQ(r.status, 0) << r.err;
  const Result info = run("info --json " + out);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(json_number(info.out, "frames"), 60);  // 120 frames at 60 fps → 2 s → 60 frames at 30 fps
  EXPECT_EQ(json_number(info.out, "joints"), 20);
  EXPECT_DOUBLE_EQ(json_number(info.out, "fps"), 30);
  fs::remove(out);
}

TEST(CliShared, CsvPositionsAgreeWithIndependentFkOnEveryFile) {
  REQUIRE_SHARED_DATA();
  const std::string csv = tmp("positions.csv");
  for (const std::string& path : puppetry::test::shared_bvh_files()) {
    SCOPED_TRACE(path);
    const Result info = run("info --json " + path);
    ASSERT_EQ(info.status, 0) << info.err;
    const double scale = json_number(info.out, "meters_per_unit"), ground = json_number(info.out, "ground_offset_m");
    const Result conv = run("convert " + path + " -o " + csv);
    ASSERT_EQ(conv.status, 0) << conv.err;
    const puppetry::test::ReferencePoses ref = puppetry::test::reference_fk(path);
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    ASSERT_EQ(line, "frame,joint,x,y,z");
    size_t rows = 0;
    double worst = 0;
    while (std::getline(in, line)) {
      std::stringstream s(line);
      std::string frame, joint, x, y, z;
      std::getline(s, frame, ',');
      std::getline(s, joint, ',');
      std::getline(s, x, ',');
      std::getline(s, y, ',');
      std::getline(s, z, ',');
      const int f = std::stoi(frame), point = static_cast<int>(rows % ref.points);
      if (point < static_cast<int>(ref.joint_names.size())) ASSERT_EQ(joint, ref.joint_names[point]);
      const Eigen::Vector3d expected = scale * ref.frames[f][point] + Eigen::Vector3d(0, ground, 0);
      worst = std::max(worst, (Eigen::Vector3d(std::stod(x), std::stod(y), std::stod(z)) - expected).norm());
      ++rows;
    }
    EXPECT_EQ(rows, ref.frames.size() * ref.points);
    EXPECT_LT(worst, 1e-5);
  }
  fs::remove(csv);
}
