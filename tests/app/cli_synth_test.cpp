// puppetry synthesize end to end: a clip from a built-in gait and from real mocap, deterministic
// per seed; bad exemplars and options refused by name, nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../test_data.h"
#include "cli.h"
#include "motion/bvh.h"
#include "motion/roles.h"
#include "motion/fk.h"

namespace {

using puppetry::test::Result;
using puppetry::test::run;
using puppetry::test::slurp;
using puppetry::test::tmp;
namespace fs = std::filesystem;

TEST(CliSynthesize, ABuiltinGaitTheSameTwice) {
  const std::string a = tmp("syn_a.bvh"), b = tmp("syn_b.bvh");
  Result r = run("synthesize builtin:dog-walk --seconds 10 --seed 3 -o " + a);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("coverage"), std::string::npos) << r.err;
  ASSERT_EQ(run("synthesize builtin:dog-walk --seconds 10 --seed 3 -o " + b).status, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  r = run("info " + a);
  EXPECT_NE(r.out.find("600 at 60 fps"), std::string::npos) << r.out;
  fs::remove(a), fs::remove(b);
}

// A long real exemplar (MANN's D1_001, 25 s), more of it made: a verdict no worse than the
// exemplar's (it passes; the voted output of GenMM warned on skating), and no metric fails that
// passes on the exemplar.
TEST(CliSynthesize, RealMocapFailsNothingItsExemplarPasses) {
  REQUIRE_SHARED_DATA();
  const std::string ex = puppetry::test::shared_file("mann-dog/bvh/D1_001_KAN01_001.bvh"), out = tmp("syn_mann.bvh");
  const Result r = run("synthesize " + ex + " --seconds 30 -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string dir_ex = tmp("syn_rep_ex"), dir_out = tmp("syn_rep_out");
  const Result a = run("validate " + ex + " --no-sim --no-sheet -o " + dir_ex);
  const Result b = run("validate " + out + " --canonical --no-sim --no-sheet -o " + dir_out);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  // The first line: the clip and its verdict.
  auto rank = [](const std::string& out) {
    const std::string first = out.substr(0, out.find('\n'));
    return first.find("fail") != std::string::npos ? 2 : first.find("warn") != std::string::npos ? 1 : first.find("pass") != std::string::npos ? 0 : 3;
  };
  ASSERT_LT(rank(a.out), 3) << a.out;
  EXPECT_LE(rank(b.out), rank(a.out)) << "the exemplar:\n" << a.out << "the synthesis:\n" << b.out;
  // The summary line lists the metrics that do not pass: "  id=value (fail)".
  for (size_t at = b.out.find("(fail)"); at != std::string::npos; at = b.out.find("(fail)", at + 1)) {
    const size_t start = b.out.rfind("  ", at) + 2;
    const std::string id = b.out.substr(start, b.out.find('=', start) - start);
    EXPECT_NE(a.out.find("  " + id + "="), std::string::npos) << id << " fails, and passes on the exemplar:\n" << a.out << b.out;
  }
  fs::remove(out), fs::remove_all(dir_ex), fs::remove_all(dir_out);
}

TEST(CliSynthesize, EvalSynthesisMeasuresAgainstTheExemplar) {
  const std::string out = tmp("syn_eval.bvh"), json = tmp("syn_eval.json");
  ASSERT_EQ(run("synthesize builtin:dog-walk --seconds 12 -o " + out).status, 0);
  Result r = run("eval-synthesis " + out + " --canonical --exemplars builtin:dog-walk --json " + json);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("coverage 1.000"), std::string::npos) << r.out;
  EXPECT_NE(slurp(json).find("\"local_diversity\""), std::string::npos);
  r = run("eval-synthesis " + out + " --canonical --exemplars builtin:human-walk");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("builtin:human-walk: another skeleton"), std::string::npos) << r.err;
  fs::remove(out), fs::remove(json);
}

// A dog's straight walk and trot made to walk a human's circle: as long as the path, on it, and
// facing round it, from the exemplars' own steps.
TEST(CliSynthesize, KeepsTheRootPathOfAnotherClip) {
  const std::string circle = tmp("syn_circle.bvh"), out = tmp("syn_circle_dog.bvh");
  ASSERT_EQ(run("gait --creature human --gait walk --yaw-rate 30 --seconds 12 -o " + circle).status, 0);
  const Result r = run("synthesize builtin:dog-walk builtin:dog-trot --keep-root-path " + circle + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const puppetry::motion::Motion path = puppetry::motion::read_bvh(circle), dog = puppetry::motion::read_bvh(out);
  EXPECT_NEAR(dog.duration_s(), path.duration_s(), 0.05);
  double worst_m = 0, turned_rad = 0;
  const puppetry::motion::Roles roles = puppetry::motion::detect_roles(dog);
  const puppetry::motion::Poses p = puppetry::motion::forward_kinematics(dog);
  const int head = roles.find(puppetry::motion::Role::Head)->joint;
  double last = 0;
  for (int f = 0; f < dog.frame_count(); ++f) {
    const double t = f * dog.frame_time_s;
    const puppetry::motion::Vec3 d = dog.root_position(f) - path.root_position(std::min(path.frame_count() - 1, static_cast<int>(std::lround(t / path.frame_time_s))));
    worst_m = std::max(worst_m, std::hypot(d.x(), d.z()));
    const puppetry::motion::Vec3 forward = p.position(f, head) - p.position(f, 0);
    const double yaw = std::atan2(forward.x(), forward.z());
    if (f > 0) turned_rad += std::remainder(yaw - last, 2 * puppetry::motion::kPi);
    last = yaw;
  }
  EXPECT_LT(worst_m, 0.05);
  EXPECT_NEAR(turned_rad, 12 * 30 * puppetry::motion::kDegToRad, 0.5);  // a whole circle and some: 6.3 rad
  fs::remove(circle), fs::remove(out);
}

TEST(CliSynthesize, BadInputIsNamed) {
  const std::string out = tmp("syn_bad.bvh");
  const std::pair<std::string, std::string> cases[] = {
      {"synthesize builtin:dog-walk builtin:human-walk -o " + out, "builtin:human-walk: another skeleton"},
      {"synthesize builtin:dog-walk --seconds 0 -o " + out, "--seconds"},
      {"synthesize builtin:dog-walk --patch 4 -o " + out, "--patch"},
      {"synthesize builtin:dog-walk --seam-cost -1 -o " + out, "--seam-cost"},
      {"synthesize " + puppetry::test::fixture("malformed/missing_brace.bvh") + " -o " + out, "missing_brace.bvh"},
      {"synthesize builtin:dog-walk --keep-root-path " + puppetry::test::fixture("malformed/missing_brace.bvh") + " -o " + out,
       "--keep-root-path " + puppetry::test::fixture("malformed/missing_brace.bvh")},
      {"synthesize builtin:dog-walk --keep-root-path builtin:human-walk --loop -o " + out, "--keep-root-path"},
  };
  for (const auto& [args, named] : cases) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
