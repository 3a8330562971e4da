// End to end: the `puppetry` binary, its outputs and its exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../reference_fk.h"
#include "../test_data.h"
#include "cli.h"
#include "motion/file_io.h"

namespace fs = std::filesystem;

namespace {

using puppetry::test::Result;
using puppetry::test::run;
using puppetry::test::tmp;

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
    // A floor found tilted is levelled: the positions turn about the footholds' middle before the drop.
    const nlohmann::json floor = nlohmann::json::parse(info.out).at(0).at("floor");
    Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
    Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
    if (floor.at("levelled").get<bool>()) {
      const auto& up = floor.at("levelled_up");
      const auto& about = floor.at("levelled_about_m");
      level = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(up[0], up[1], up[2]), Eigen::Vector3d::UnitY());
      pivot = Eigen::Vector3d(about[0], about[1], about[2]);
    }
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
      if (point < static_cast<int>(ref.joint_names.size())) {
        ASSERT_EQ(joint, ref.joint_names[point]);
      }
      const Eigen::Vector3d expected = pivot + level * (scale * ref.frames[f][point] - pivot) + Eigen::Vector3d(0, ground, 0);
      worst = std::max(worst, (Eigen::Vector3d(std::stod(x), std::stod(y), std::stod(z)) - expected).norm());
      ++rows;
    }
    EXPECT_EQ(rows, ref.frames.size() * ref.points);
    EXPECT_LT(worst, 1e-5);
  }
  fs::remove(csv);
}

TEST(CliCreatures, ListAndShow) {
  const Result list = run("creature list");
  ASSERT_EQ(list.status, 0) << list.err;
  for (const char* name : {"human", "dog", "hexapod"}) EXPECT_NE(list.out.find(name), std::string::npos);
  const Result dog = run("creature show dog");
  ASSERT_EQ(dog.status, 0) << dog.err;
  EXPECT_NE(dog.out.find("pantograph"), std::string::npos);
  EXPECT_NE(dog.out.find("gallop"), std::string::npos);
  const Result toml = run("creature show dog --toml");
  EXPECT_NE(toml.out.find("kind = \"quadruped\""), std::string::npos);
  const Result unknown = run("creature show unicorn");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("unknown creature 'unicorn'"), std::string::npos) << unknown.err;
}

TEST(CliGait, WritesClipStripAndSummary) {
  const std::string bvh = tmp("trot.bvh"), svg = tmp("trot.svg"), json = tmp("trot.json");
  const Result r = run("gait --creature dog --gait trot --froude 0.4 --seconds 3 --phase 0.25 -o " + bvh + " --strip " + svg +
                       " --summary " + json);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("dog trot"), std::string::npos) << r.out;
  const Result info = run("info --json " + bvh);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(json_number(info.out, "joints"), 21);
  EXPECT_EQ(json_number(info.out, "frames"), 180);
  const std::string text = puppetry::motion::read_file(svg);
  EXPECT_EQ(text.rfind("<svg", 0), 0u);
  EXPECT_NE(text.find("<polyline"), std::string::npos);
  const std::string summary = puppetry::motion::read_file(json);
  EXPECT_NEAR(json_number(summary, "froude"), 0.4, 1e-9);
  EXPECT_NEAR(json_number(summary, "phase"), 0.25, 1e-9);
  for (const std::string& f : {bvh, svg, json}) fs::remove(f);
}

TEST(CliGait, ImpossibleRequestsExitTwoAndWriteNothing) {
  const std::string out = tmp("never.bvh");
  fs::remove(out);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"gait --creature unicorn -o " + out, "unknown creature"},
      {"gait --creature dog --froude -1 -o " + out, "froude"},
      {"gait --creature dog --froude 0.3 --speed 1 -o " + out, "not both"},
      {"gait --creature human --gait gallop -o " + out, "walk, jog, run, idle, sit"},
      {"gait --creature dog --seconds 0 -o " + out, "seconds"},
      {"gait --creature dog -o " + tmp("never.txt"), ".bvh"},
  };
  for (const auto& [args, words] : cases) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  const std::string plan = tmp("broken.toml");
  std::ofstream(plan) << "name = \"x\"\nkind = \"biped\"\nskeleton = \"builtin:human\"\nmass_kg = [\n";
  const Result r = run("gait --creature " + plan + " -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(plan + ":"), std::string::npos) << r.err;
  fs::remove(plan);
}

TEST(CliGait, PairsWriteAManifestAndASummary) {
  const std::string dir = tmp("pairs");
  fs::remove_all(dir);
  const Result r = run("pairs --a human --b dog --gaits walk,trot --froude 0.3 --seconds 2 --strips -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/manifest.json"));
  EXPECT_TRUE(fs::exists(dir + "/human_jog_fr0.30_ph0.00.bvh"));
  EXPECT_TRUE(fs::exists(dir + "/dog_trot_fr0.30_ph0.00.svg"));
  EXPECT_NE(r.out.find("2 pairs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("jog"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(CliGait, BuiltinMotionsAndStripsOfAnyClip) {
  const Result info = run("info builtin:hexapod-tripod");
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("20 joints"), std::string::npos);
  EXPECT_EQ(run("info builtin:cat-walk").status, 2);
  const std::string svg = tmp("strip.svg");
  ASSERT_EQ(run("strip builtin:dog-gallop -o " + svg + " --panels 4").status, 0);
  EXPECT_TRUE(fs::exists(svg));
  fs::remove(svg);
  EXPECT_EQ(run("strip builtin:dog-gallop -o " + tmp("strip.png")).status, 2);
}

TEST(CliModel, WritesTheMujocoModelOfACreatureOrAClip) {
  const std::string xml = tmp("dog.xml");
  const Result dog = run("model --creature dog -o " + xml);
  ASSERT_EQ(dog.status, 0) << dog.err;
  EXPECT_NE(dog.out.find("21 bodies, 60 hinges, 4 feet, 25.00 kg"), std::string::npos) << dog.out;
  const std::string text = puppetry::motion::read_file(xml);
  EXPECT_NE(text.find("<freejoint name=\"root\"/>"), std::string::npos);
  EXPECT_NE(text.find("biastype=\"affine\""), std::string::npos);
  const Result clip = run("model builtin:human-walk -o " + xml);
  ASSERT_EQ(clip.status, 0) << clip.err;
  EXPECT_NE(clip.out.find("2 feet"), std::string::npos) << clip.out;
  // A built-in gait is taken as it is: the hexapod, knees above its body, stays the right way up.
  ASSERT_EQ(run("model builtin:hexapod-tripod -o " + xml).status, 0);
  const std::string hexapod = puppetry::motion::read_file(xml);
  EXPECT_NE(hexapod.find("<body name=\"Thorax\" pos=\"0 0 0.1\""), std::string::npos) << hexapod.substr(0, 600);
  EXPECT_EQ(run("model -o " + xml).status, 2);
  EXPECT_EQ(run("model --creature dog -o " + tmp("dog.mjcf")).status, 2);
  EXPECT_EQ(run("model --creature dog --timestep 0 -o " + xml).status, 2);
  fs::remove(xml);
}

TEST(CliValidate, ABatchListsEveryClipAndNamesTheUnreadable) {
  const std::string in = tmp("batch_in"), out = tmp("batch_out");
  fs::remove_all(in);
  fs::remove_all(out);
  fs::create_directories(in + "/sub");
  ASSERT_EQ(run("gait --creature dog --gait trot --seconds 3 -o " + in + "/trot.bvh").status, 0);
  ASSERT_EQ(run("gait --creature human --gait walk --seconds 3 -o " + in + "/sub/walk.bvh").status, 0);
  std::ofstream(in + "/broken.bvh") << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";
  // A clip linked in from elsewhere is reported under -o, by its name in the folder, never beside its target.
  const std::string elsewhere = tmp("batch_elsewhere");
  fs::remove_all(elsewhere);
  fs::create_directories(elsewhere);
  ASSERT_EQ(run("gait --creature dog --gait walk --seconds 2 -o " + elsewhere + "/walk.bvh").status, 0);
  fs::create_symlink(elsewhere + "/walk.bvh", in + "/linked.bvh");
  const Result r = run("validate --batch " + in + "/ --no-sim -o " + out);
  EXPECT_EQ(r.status, 1) << r.err;  // one clip could not be read
  const std::string html = puppetry::motion::read_file(out + "/index.html");
  EXPECT_NE(html.find("4 clips"), std::string::npos) << html;
  EXPECT_TRUE(fs::exists(out + "/linked/report.json"));
  EXPECT_EQ(std::distance(fs::directory_iterator(elsewhere), fs::directory_iterator{}), 1) << "only walk.bvh there";
  EXPECT_NE(html.find("could not be read"), std::string::npos);
  EXPECT_NE(html.find("href=\"trot/report.html\""), std::string::npos);
  EXPECT_NE(html.find("href=\"sub/walk/report.html\""), std::string::npos);
  EXPECT_NE(html.find("broken.bvh"), std::string::npos);  // the error names the file
  EXPECT_TRUE(fs::exists(out + "/sub/walk/report.json"));
  EXPECT_NE(html.find("trot</td>"), std::string::npos) << "the trot's gait phase is named";
  fs::remove_all(in);
  fs::remove_all(out);
  fs::remove_all(elsewhere);
}

// CMU's files start with a synthetic T-pose frame; validating from it would start the rollouts
// with a jump. The report drops it and says so.
TEST(CliValidateShared, CmusSyntheticTPoseFrameIsDroppedAndReported) {
  REQUIRE_SHARED_DATA();
  const std::string dir = tmp("validate_cmu");
  fs::remove_all(dir);
  const Result r = run("validate " + puppetry::test::shared_file("cmu-cgspeed-mb/02_01.bvh") + " --no-sim -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string json = puppetry::motion::read_file(dir + "/report.json");
  EXPECT_EQ(json_number(json, "dropped_leading_frames"), 1);
  EXPECT_EQ(json_number(json, "frames"), 343);  // of 344
  EXPECT_NE(puppetry::motion::read_file(dir + "/report.html").find("the file's first 1 frame dropped"), std::string::npos);
  fs::remove_all(dir);
  // info says so too, and validate is what drops them.
  const Result info = run("info --json " + puppetry::test::shared_file("cmu-cgspeed-mb/07_12.bvh"));
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(json_number(info.out, "leading_jump_frames"), 2);
  const Result text = run("info " + puppetry::test::shared_file("cmu-cgspeed-mb/07_12.bvh"));
  EXPECT_NE(text.out.find("the first 2 cut off from the take by a jump"), std::string::npos) << text.out;
}

TEST(CliValidateShared, CorrectionsKeepTheMannDogWalkingWherePlainTrackingFalls) {
  REQUIRE_SHARED_DATA();
  // The walk's first 7.5 s: through the turns where plain tracking falls (at 3–4 s).
  const std::string clip = tmp("walk_450.bvh");
  const Result cut = run("convert " + puppetry::test::shared_file("mann-dog/bvh/D1_047z_KAN01_004.bvh") + " --crop 0:450 -o " + clip);
  ASSERT_EQ(cut.status, 0) << cut.err;
  // The default controller (predictive sampling) and the window search.
  for (const std::string& controller : {"predictive sampling", "window search"}) {
    SCOPED_TRACE(controller);
    const std::string dir = tmp("validate_corrected");
    fs::remove_all(dir);
    const Result r = run("validate " + clip + (controller == "window search" ? " --search" : "") + " --no-sheet -o " + dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find(": corrected rollout "), std::string::npos) << "no progress shown: " << r.err;
    EXPECT_NE(r.err.find(controller + " kept it up 450/450 frames"), std::string::npos) << r.err;
    const std::string json = puppetry::motion::read_file(dir + "/report.json");
    EXPECT_NE(json.find("\"controller\": \"" + controller + "\""), std::string::npos) << json;
    EXPECT_LT(json_number(json, "plain_frames"), 400) << json;
    EXPECT_EQ(json_number(json, "unassisted_frames"), 450) << json;
    EXPECT_LT(json_number(json, "median_tracking_error_m"), 0.08) << json;
    EXPECT_NE(puppetry::motion::read_file(dir + "/report.html").find("unassisted rollout, corrected: 450/450 frames"), std::string::npos);
    EXPECT_TRUE(fs::exists(dir + "/search_offsets.bin"));
    fs::remove_all(dir);
  }
  fs::remove(clip);
}

TEST(CliValidate, WritesReportsAndRefusesBadInput) {
  const std::string dir = tmp("validate");
  fs::remove_all(dir);
  const Result r = run("validate builtin:dog-walk --creature dog --no-sim -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("pass"), std::string::npos) << r.out;
  const std::string json = puppetry::motion::read_file(dir + "/report.json");
  EXPECT_NE(json.find("\"residual_force\""), std::string::npos);
  EXPECT_NE(json.find("\"verdict\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/report.html"));
  // A clip that is not the named creature's is a model/motion mismatch, not a crash.
  const Result wrong = run("validate builtin:human-walk --creature dog --no-sim -o " + dir);
  EXPECT_EQ(wrong.status, 2);
  EXPECT_NE(wrong.err.find("mismatch"), std::string::npos) << wrong.err;
  EXPECT_EQ(run("validate -o " + dir).status, 2);
  // A controller that does not exist is refused by name.
  const Result controller = run("validate builtin:dog-walk --controller magic -o " + dir);
  EXPECT_EQ(controller.status, 2);
  EXPECT_NE(controller.err.find("--controller"), std::string::npos) << controller.err;
  fs::remove_all(dir);
}
