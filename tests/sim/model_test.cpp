// MuJoCo models from skeletons: they compile, weigh what the plan says, reproduce the motion's FK,
// load in MuJoCo's own tools, and replay motions against the floor.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../test_data.h"
#include "models/creature.h"
#include "models/gait.h"
#include "models/mjcf.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/normalise.h"
#include "motion/quat.h"
#include "sim/model.h"
#include "sim/replay.h"
#include "sim/support.h"

namespace puppetry {
namespace {

namespace fs = std::filesystem;

motion::Motion gait(const std::string& creature, const std::string& name, double seconds = 4) {
  models::GaitOptions o;
  o.gait = name;
  o.seconds = seconds;
  return models::generate_gait(models::load_creature(creature), o).motion;
}

std::string run_command(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  ::pclose(p);
  return out;
}

class BuiltinModel : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltinModel, CompilesWeighsRightAndMatchesTheMotion) {
  const models::Creature c = models::load_creature(GetParam());
  const sim::Creature s = sim::Creature::build(models::body_spec(c));
  EXPECT_NEAR(mj_getTotalmass(s.model.get()), c.plan.mass_kg, 1e-5 * c.plan.mass_kg);
  EXPECT_EQ(s.sole_site.size(), c.legs.size());
  for (int g : s.sole_geom) EXPECT_GE(g, 0);
  const std::string name = models::find_gait(c.plan.kind, "walk").name;
  const motion::Motion m = gait(GetParam(), name);
  for (int frame : {0, 37, 150}) sim::check_model_matches_motion(s, m, frame);
  // Standing at rest on the floor: soles touch it, nothing else does, nothing sinks.
  const sim::ReplayTrace t = sim::kinematic_replay(s, motion::rest_motion(c.skeleton, 1, 1.0 / 60));
  EXPECT_LT(t.penetration_m[0], 1e-6);
  EXPECT_FALSE(t.other_touch[0]);
  for (int k = 0; k < t.feet; ++k) EXPECT_NEAR(t.sole_height_m[k], 0, 1e-6);
}

TEST_P(BuiltinModel, LoadsInMujocoTestxml) {
  const models::Creature c = models::load_creature(GetParam());
  // testxml writes _tempfile_.xml into its working directory: one directory per case, or parallel cases race.
  const fs::path dir = fs::temp_directory_path() / ("puppetry_testxml_" + GetParam() + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "model.xml").string();
  std::ofstream(path) << models::make_mjcf(models::body_spec(c)).xml;
  const std::string out = run_command("cd '" + dir.string() + "' && mujoco-testxml model.xml");
  EXPECT_EQ(out.find("Error"), std::string::npos) << out;
  EXPECT_NE(out.find("Max difference"), std::string::npos) << out;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Builtin, BuiltinModel, ::testing::Values("human", "dog", "hexapod"));

// A flat sole is a box as wide as a foot: standing, its floor contacts lie on both sides of its
// length, so the foot can push a moment about it (a heel-to-toe capsule touches along one line
// and rolls sideways). A paw stays a ball.
TEST(SimModel, AFlatSoleStandsOnItsWholeWidth) {
  const models::Creature human = models::load_creature("human");
  const sim::Creature s = sim::Creature::build(models::body_spec(human));
  const std::vector<double> qpos = models::motion_qpos(motion::rest_motion(human.skeleton, 1, 1.0 / 60), s.mjcf);
  sim::DataPtr d(mj_makeData(s.model.get()));
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  d->qpos[2] -= 0.002;  // pressed a little into the floor, so every corner touches
  mj_forward(s.model.get(), d.get());
  for (int g : s.sole_geom) {
    ASSERT_EQ(s.model->geom_type[g], mjGEOM_BOX);
    const mjtNum* frame = d->geom_xmat + 9 * g;  // row-major: column 1 is across the foot
    const double length = 2 * s.model->geom_size[3 * g];
    double lo = 1e9, hi = -1e9;
    int touching = 0;
    for (int i = 0; i < d->ncon; ++i) {
      if (d->contact[i].geom1 != g && d->contact[i].geom2 != g) continue;
      const mjtNum* p = d->contact[i].pos;
      const mjtNum* c = d->geom_xpos + 3 * g;
      const double across = (p[0] - c[0]) * frame[1] + (p[1] - c[1]) * frame[4] + (p[2] - c[2]) * frame[7];
      lo = std::min(lo, across), hi = std::max(hi, across), ++touching;
    }
    EXPECT_GE(touching, 4) << "sole geom " << g;
    EXPECT_GT(hi - lo, 0.3 * length) << "sole geom " << g << ": its contacts span " << hi - lo << " m across a " << length << " m foot";
  }
  const models::Creature dog = models::load_creature("dog");
  const sim::Creature paws = sim::Creature::build(models::body_spec(dog));
  for (int g : paws.sole_geom) EXPECT_EQ(paws.model->geom_type[g], mjGEOM_SPHERE);
}

// A flat sole lies square to the floor the clip plants its foot on, which need not be the floor of
// the rest pose: a captured human's rest is a double support, a heel strike and a push-off.
TEST(SimModel, AFlatSoleLiesSquareToTheFloorItsFootStandsOn) {
  const models::Creature human = models::load_creature("human");
  models::BodySpec spec = models::body_spec(human);
  // The built-in walk plants its feet as they are at rest.
  const motion::Motion walk = gait("human", "walk", 3);
  const std::vector<motion::Vec3> flat = models::stance_sole_up(spec, walk, motion::label_contacts(walk, human.roles()));
  ASSERT_EQ(flat.size(), spec.feet.size());
  for (const motion::Vec3& up : flat) EXPECT_GT(up.y(), std::cos(0.03)) << up.transpose();
  // A foot that stands 0.3 rad pitched from its rest.
  const motion::Vec3 up = motion::rotate(motion::from_angle_axis(0.3, motion::Vec3::UnitX()), motion::Vec3::UnitY());
  spec.sole_up.assign(spec.feet.size(), up);
  const sim::Creature s = sim::Creature::build(spec);
  const std::vector<double> qpos = models::motion_qpos(motion::rest_motion(human.skeleton, 1, 1.0 / 60), s.mjcf);
  sim::DataPtr d(mj_makeData(s.model.get()));
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  mj_kinematics(s.model.get(), d.get());
  const motion::Vec3 up_mj = models::to_mujoco(up);
  const std::vector<motion::Vec3> rest = human.skeleton.rest_positions();
  for (size_t k = 0; k < spec.feet.size(); ++k) {
    SCOPED_TRACE(k);
    const int g = s.sole_geom[k];
    const mjtNum* frame = d->geom_xmat + 9 * g;  // row-major: column 2 is the box's normal
    EXPECT_NEAR(frame[2] * up_mj.x() + frame[5] * up_mj.y() + frame[8] * up_mj.z(), 1.0, 1e-6);
    // The sole's bottom on the plane through the foot's lowest point along that up.
    double lowest = 1e9;
    for (int p : human.skeleton.subtree_points(spec.feet[k])) lowest = std::min(lowest, up.dot(rest[p] - rest[spec.feet[k]]));
    const int body = s.body_of_joint[spec.feet[k]];
    const motion::Vec3 site(d->site_xpos[3 * s.sole_site[k]], d->site_xpos[3 * s.sole_site[k] + 1], d->site_xpos[3 * s.sole_site[k] + 2]);
    const motion::Vec3 joint(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
    EXPECT_NEAR(up_mj.dot(site - joint), lowest, 1e-6);
  }
}

TEST(SimModel, AMismatchedMotionIsRefused) {
  const sim::Creature dog = sim::Creature::build(models::body_spec(models::load_creature("dog")));
  const motion::Motion m = motion::rescale(gait("dog", "trot", 1), 1.2);  // a bigger dog than the model
  try {
    sim::check_model_matches_motion(dog, m);
    FAIL() << "no error";
  } catch (const motion::Error& e) {
    EXPECT_NE(std::string(e.what()).find("model/motion mismatch"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim::check_model_matches_motion(dog, gait("human", "walk", 1)), motion::Error);
  EXPECT_THROW(sim::load_mjcf("<mujoco><worldbody><geom size=\"x\"/></worldbody></mujoco>"), motion::Error);
}

TEST(SimReplay, SeesASunkMotionAndFeetOnTheFloor) {
  const models::Creature c = models::load_creature("dog");
  const sim::Creature s = sim::Creature::build(models::body_spec(c));
  const motion::Motion m = gait("dog", "trot");
  const sim::ReplayTrace ok = sim::kinematic_replay(s, m);
  double deepest = 0;
  int touching = 0;
  for (int f = 0; f < ok.frames; ++f) {
    deepest = std::max(deepest, ok.penetration_m[f]);
    for (int k = 0; k < ok.feet; ++k) touching += ok.sole_touch[f * ok.feet + k];
  }
  EXPECT_LT(deepest, 0.003);
  EXPECT_GT(touching, ok.frames);  // a trot has about two feet down at a time
  const sim::ReplayTrace sunk = sim::kinematic_replay(s, motion::translate(m, motion::Vec3(0, -0.05, 0)));
  for (int f = 0; f < sunk.frames; ++f) {
    bool down = false;
    for (int k = 0; k < ok.feet; ++k) down = down || ok.sole_touch[f * ok.feet + k];
    if (down) {
      EXPECT_GT(sunk.penetration_m[f], 0.049) << f;  // a planted foot is now 5 cm deep
    }
  }
}

TEST(SimModelShared, RealSkeletonsWithoutABodyPlan) {
  REQUIRE_SHARED_DATA();
  for (const char* rel : {"mann-dog/bvh/D1_001_KAN01_001.bvh", "cmu-cgspeed-mb/02_01.bvh", "mesh2motion-cc0/bvh/horse_Walk.bvh",
                          "mesh2motion-cc0/bvh/spider_Walk.bvh"}) {
    SCOPED_TRACE(rel);
    const motion::Motion m = motion::normalise(motion::read_bvh(test::shared_file(rel)));
    const models::BodySpec spec = models::body_spec(m.skeleton, motion::detect_roles(m));
    EXPECT_GT(spec.mass_kg, 0);
    const sim::Creature s = sim::Creature::build(spec);
    for (int frame : {0, m.frame_count() / 2}) sim::check_model_matches_motion(s, m, frame);
  }
}

TEST(Support, DistancesOutsideTheHull) {
  const std::vector<sim::FloorPoint> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}};
  EXPECT_EQ(sim::convex_hull(square).size(), 4u);
  EXPECT_DOUBLE_EQ(sim::distance_outside_hull_m(square, {0.3, 0.6}), 0);
  EXPECT_NEAR(sim::distance_outside_hull_m(square, {1.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(sim::distance_outside_hull_m(square, {2, 2}), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(sim::distance_outside_hull_m({{0, 0}, {2, 0}}, {1, 0.3}), 0.3, 1e-12);  // a segment: two feet
  EXPECT_NEAR(sim::distance_outside_hull_m({{1, 1}}, {1, 0}), 1, 1e-12);              // one paw
}

}  // namespace
}  // namespace puppetry
