// The view: the rollout it shows is the validation's, frames show the body standing on the floor,
// the ghost is there when asked for, rendering is deterministic, reports' findings read back.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "models/creature.h"
#include "models/gait.h"
#include "sim/tracking.h"
#include "validate/corruption.h"
#include "validate/report.h"
#include "validate/subject.h"
#include "view/findings.h"
#include "view/gl_context.h"
#include "view/render.h"

namespace puppetry {
namespace {

validate::Subject builtin(const std::string& creature, const std::string& gait, double seconds = 3) {
  const models::Creature c = models::load_creature(creature);
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = seconds;
  return validate::subject_of(models::generate_gait(c, o).motion, creature, creature + "-" + gait);
}

// Pixels of the creature's default colour (tan, lit or shaded): red over blue, not grey, not sky.
bool tan(const uint8_t* p) { return p[0] > p[2] + 25 && p[0] >= p[1]; }

int count(const view::Image& image, bool (*is)(const uint8_t*)) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += is(image.at(x, y));
  return n;
}

TEST(ViewRollout, IsTheValidationsRollout) {
  for (const auto& [creature, gait] : {std::pair<std::string, std::string>{"dog", "trot"}, {"human", "walk"}}) {
    const view::Stage stage = view::make_stage(builtin(creature, gait), nullptr, "");
    const view::Figure& t = *stage.target;
    for (view::RolloutMode mode : {view::RolloutMode::Plain, view::RolloutMode::Assisted}) {
      sim::TrackingOptions o;
      o.assist = mode == view::RolloutMode::Assisted;
      const sim::TrackingTrace trace = sim::track(t.creature, t.subject.motion, o, &t.dynamics.hinge_torque_nm, &t.labels);
      view::Rollout r(t, mode);
      r.simulate_to(t.frames() - 1);
      EXPECT_EQ(r.fall_frame() < 0 ? t.frames() : r.fall_frame(), trace.survived_frames) << creature << " " << gait;
      for (int f = 1; f < std::min(trace.survived_frames, t.frames()); f += 17) {
        EXPECT_NEAR(r.check(f).tracking_error_m, trace.tracking_error_m[f], 1e-12) << creature << " frame " << f;
      }
    }
  }
}

// The report's search, through its file, replays to the same frame the search reached.
TEST(ViewRollout, ReplaysTheReportsSearch) {
  validate::Subject s = builtin("dog", "canter", 1.2);
  validate::AnalysisOptions ao;
  ao.search = true;
  ao.froude_leg_m = s.leg_m;
  const validate::ClipAnalysis a = validate::analyse_clip(s.motion, s.spec, s.roles, ao);
  ASSERT_TRUE(a.search.has_value()) << "plain tracking keeps a dog's canter up: no search to replay";
  ASSERT_GT(a.search->frames, a.search->plain_frames);
  const std::string path = (std::filesystem::temp_directory_path() / "puppetry_view_search.bin").string();
  {
    std::ofstream(path, std::ios::binary) << validate::search_offsets_file(*a.search);
  }
  int frames = 0;
  validate::SearchOutcome read = validate::read_search_offsets(path, &frames);
  EXPECT_EQ(read.target_offset_rad, a.search->target_offset_rad);
  view::Stage stage = view::make_stage(std::move(s), nullptr, "");
  view::add_search(*stage.target, std::move(read.target_offset_rad), frames, read.nu, path);
  view::Rollout plain(*stage.target, view::RolloutMode::Plain), searched(*stage.target, view::RolloutMode::Search);
  plain.simulate_to(frames - 1);
  searched.simulate_to(frames - 1);
  EXPECT_EQ(plain.fall_frame(), a.search->plain_frames);
  EXPECT_EQ(searched.fall_frame() < 0 ? frames : searched.fall_frame(), a.search->frames);
  // A file cut short, or of another clip, is refused by name.
  const std::string whole = validate::search_offsets_file(*a.search);
  {
    std::ofstream(path, std::ios::binary) << whole.substr(0, whole.size() - 100);
  }
  try {
    validate::read_search_offsets(path, &frames);
    FAIL() << "a cut file read";
  } catch (const motion::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(view::add_search(*stage.target, std::vector<double>(10, 0.0), 5, 2, path), motion::Error);
  std::filesystem::remove(path);
}

class ViewRender : public ::testing::Test {
 protected:
  void SetUp() override {
    try {
      gl_ = std::make_unique<view::OffscreenGl>();
    } catch (const view::Unavailable& e) {
      if (std::getenv("CI")) FAIL() << e.what();  // CI has Mesa's EGL: rendering must work there
      GTEST_SKIP() << e.what();
    }
  }
  std::unique_ptr<view::OffscreenGl> gl_;
};

TEST_F(ViewRender, ADogFrameShowsItsBodyStandingOnTheFloor) {
  const view::Stage stage = view::make_stage(builtin("dog", "walk"), nullptr, "");
  const view::Figure& t = *stage.target;
  const mjModel* m = t.creature.model.get();
  constexpr int kW = 320, kH = 240;
  view::Rollout rollout(t, view::RolloutMode::Plain);
  view::SceneBuilder builder(stage);
  view::Renderer renderer(stage, kW, kH);
  sim::DataPtr d(mj_makeData(m));
  view::Overlays o;
  o.ghost = false, o.contact_labels = false;
  const int f = t.frames() / 2;
  rollout.state_at(f, d.get());
  ASSERT_LT(rollout.fall_frame(), 0) << "the dog's walk stays up under plain tracking";
  builder.aim(view::CameraMode::Follow, f);
  builder.build({f, d.get(), &rollout}, o);
  const view::Image image = renderer.draw(builder.scene());
  const std::vector<int> segments = renderer.draw_segments(builder.scene());
  const mjvScene& scene = builder.scene();
  auto geom_at = [&](int x, int y) {
    const int s = segments[static_cast<size_t>(y) * kW + x];
    return s >= 0 && s < scene.ngeom && scene.geoms[s].objtype == mjOBJ_GEOM ? scene.geoms[s].objid : -1;
  };
  // The silhouette (every pixel of a geom of the creature's bodies): a plausible share of the frame.
  int body = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) body += geom_at(x, y) >= 0 && m->geom_bodyid[geom_at(x, y)] != 0;
  EXPECT_GT(body, 0.04 * kW * kH);
  EXPECT_LT(body, 0.5 * kW * kH);
  // The lit frame agrees: its pixels of the creature's colour cover most of the silhouette.
  EXPECT_GT(count(image, tan), 0.5 * body);
  // Each foot the labels put down: its sole's lowest pixels meet the floor point under the sole's centre.
  int planted = 0;
  for (size_t k = 0; k < t.creature.sole_site.size(); ++k) {
    if (!t.labels.in_contact(static_cast<int>(k), f)) continue;
    const double* sole = d->geom_xpos + 3 * t.creature.sole_geom[k];
    const double floor_point[3] = {sole[0], sole[1], 0};
    double column = 0, row = 0;
    ASSERT_TRUE(view::project_to_pixel(scene, kW, kH, floor_point, &column, &row));
    int lowest = -1, left = kW, right = -1;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (geom_at(x, y) == t.creature.sole_geom[k]) lowest = std::max(lowest, y), left = std::min(left, x), right = std::max(right, x);
    ASSERT_GE(lowest, 0) << "foot " << k << "'s sole is not in the frame";
    EXPECT_NEAR(lowest, row, 4) << "foot " << k << ": its sole ends " << row - lowest << " px above the floor point under it";
    // Across: near its pixels (the other legs may hide part of the sole).
    EXPECT_GE(column, left - 10) << "foot " << k;
    EXPECT_LE(column, right + 10) << "foot " << k;
    ++planted;
  }
  EXPECT_GE(planted, 2);
  // The check can tell: the same body held a fifth of its leg up ends well above those floor points.
  d->qpos[2] += 0.2 * t.subject.leg_m;
  mj_forward(m, d.get());
  builder.build({f, d.get(), &rollout}, o);
  const std::vector<int> raised = renderer.draw_segments(builder.scene());
  for (size_t k = 0; k < t.creature.sole_site.size(); ++k) {
    if (!t.labels.in_contact(static_cast<int>(k), f)) continue;
    int lowest = -1, lowest_before = -1;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        auto is_sole = [&](const std::vector<int>& seg) {
          const int s = seg[static_cast<size_t>(y) * kW + x];
          return s >= 0 && s < scene.ngeom && scene.geoms[s].objtype == mjOBJ_GEOM && scene.geoms[s].objid == t.creature.sole_geom[k];
        };
        if (is_sole(raised)) lowest = std::max(lowest, y);
        if (is_sole(segments)) lowest_before = std::max(lowest_before, y);
      }
    EXPECT_GT(lowest_before - lowest, 8) << "foot " << k << " raised: " << lowest_before << " → " << lowest;
  }
}

TEST_F(ViewRender, TheGhostShowsWhenOnAndNotWhenOff) {
  const view::Stage stage = view::make_stage(builtin("dog", "walk"), nullptr, "");
  view::RenderOptions o;
  o.width = 200, o.height = 150;
  o.label = false;
  view::Image with, without;
  view::render_frames(stage, o, [&](int, const view::Image& i) { return with = i, false; });
  o.overlays.ghost = false;
  view::render_frames(stage, o, [&](int, const view::Image& i) { return without = i, false; });
  int bluer = 0;
  for (size_t i = 0; i < with.rgb.size(); i += 3) {
    const int shift = (with.rgb[i + 2] - with.rgb[i]) - (without.rgb[i + 2] - without.rgb[i]);
    bluer += shift > 20;
  }
  EXPECT_GT(bluer, 0.02 * o.width * o.height) << "the ghost tints the body and the floor around it blue";
  // The ghost's colour itself: blue over red and green where it covers the floor.
  int ghostly = 0;
  for (size_t i = 0; i < with.rgb.size(); i += 3) ghostly += with.rgb[i + 2] > with.rgb[i] + 60 && with.rgb[i + 2] > with.rgb[i + 1] + 20;
  int before = 0;
  for (size_t i = 0; i < without.rgb.size(); i += 3) before += without.rgb[i + 2] > without.rgb[i] + 60 && without.rgb[i + 2] > without.rgb[i + 1] + 20;
  EXPECT_GT(ghostly, before + 50);
}

TEST_F(ViewRender, TheSameInputsGiveTheSameBytes) {
  const view::Stage stage = view::make_stage(builtin("human", "walk"), nullptr, "");
  view::RenderOptions o;
  o.width = 160, o.height = 120;
  o.overlays.support = o.overlays.com = o.overlays.trails = o.overlays.contact_forces = true;
  const std::string a = view::png_bytes(view::render_sheet(stage, o, 4, 2));
  const std::string b = view::png_bytes(view::render_sheet(stage, o, 4, 2));
  EXPECT_EQ(a, b);
  const view::Image sheet = view::render_sheet(stage, o, 4, 2);
  EXPECT_EQ(sheet.width, 2 * 160 + 2);
  EXPECT_EQ(sheet.height, 2 * 120 + 2);
}

TEST_F(ViewRender, TheSourceStandsBesideInItsColour) {
  const view::Stage stage = view::make_stage(builtin("dog", "walk"), std::make_unique<validate::Subject>(builtin("human", "walk")), "");
  view::RenderOptions o;
  o.width = 240, o.height = 160;
  o.label = false;
  view::Image image;
  view::render_frames(stage, o, [&](int, const view::Image& i) { return image = i, false; });
  auto green = [](const uint8_t* p) { return p[1] > p[0] + 30 && p[1] > p[2] + 30; };
  EXPECT_GT(count(image, green), 100) << "the human source in green beside the dog";
  o.overlays.source = false;
  view::render_frames(stage, o, [&](int, const view::Image& i) { return image = i, false; });
  EXPECT_EQ(count(image, green), 0) << "nothing green without the source";
}

TEST_F(ViewRender, ALegBentPastItsRangeTurnsRed) {
  validate::Subject s = builtin("dog", "walk");
  s.motion = validate::corrupt(s.motion, s.roles, s.leg_m, validate::Corruption::PastJointLimit);
  const view::Stage stage = view::make_stage(std::move(s), nullptr, "");
  view::RenderOptions o;
  o.width = 320, o.height = 240;
  o.label = false;
  o.overlays.ghost = false;
  auto red = [](const uint8_t* p) { return p[0] > 120 && p[0] > 3 * p[1] && p[0] > 3 * p[2]; };
  view::Image image;
  view::render_frames(stage, o, [&](int, const view::Image& i) { return image = i, false; });
  if (std::getenv("PUPPETRY_DEBUG_VIEW")) view::write_png("/tmp/puppetry_view_limit.png", image);
  EXPECT_GT(count(image, red), 30) << "the bent knee's leg in red";
  o.overlays.limits = false;
  view::render_frames(stage, o, [&](int, const view::Image& i) { return image = i, false; });
  EXPECT_EQ(count(image, red), 0);
}

TEST(ViewFindings, ReadBackFromAReport) {
  const validate::Subject s = builtin("dog", "walk");
  validate::AnalysisOptions ao;
  ao.simulate = false;
  const validate::ClipAnalysis a = validate::analyse_clip(s.motion, s.spec, s.roles, ao);
  const std::string path = (std::filesystem::temp_directory_path() / "puppetry_view_report.json").string();
  std::ofstream(path) << validate::report_json(a, {"dog walk", "dog", ""});
  const view::Findings read = view::read_findings(path, s.motion.frame_time_s);
  const view::Findings direct = view::findings_of(a, "memory");
  ASSERT_EQ(read.metrics.size(), direct.metrics.size());
  for (size_t i = 0; i < read.metrics.size(); ++i) {  // in the table's order, as the report's page lists them
    EXPECT_EQ(read.metrics[i].id, direct.metrics[i].id);
    EXPECT_EQ(read.metrics[i].verdict, direct.metrics[i].verdict) << read.metrics[i].id;
  }
  EXPECT_EQ(read.verdict, validate::verdict_name(a.verdict));
  std::ofstream(path) << "{\"verdict\": \"pass\"}";
  try {
    view::read_findings(path, 0.01);
    FAIL() << "a report without metrics read";
  } catch (const motion::Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"metrics\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace puppetry
