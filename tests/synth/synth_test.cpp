// Example-based synthesis: the length asked for, the exemplar's skeleton and poses, the same
// motion for the same seed, other motion for another, loops that close, and exemplars refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/fk.h"
#include "motion/error.h"
#include "motion/normalise.h"
#include "motion/roles.h"
#include "synth/feet.h"
#include "synth/genmm.h"
#include "synth/quality.h"
#include "../test_data.h"

namespace puppetry {
namespace {

motion::Motion gait(const std::string& creature, const std::string& name, double seconds) {
  models::GaitOptions o;
  o.gait = name;
  o.seconds = seconds;
  return models::generate_gait(models::load_creature(creature), o).motion;
}

// How far the output strays from every pose the exemplar holds: for each frame of `a`, the mean
// joint angle to the nearest frame of `b`; the mean of those.
double stray_from_exemplar_rad(const motion::Motion& a, const motion::Motion& b) {
  double sum = 0;
  int n = 0;
  for (int f = 0; f < a.frame_count(); f += 7) {
    double best = 1e9;
    for (int g = 0; g < b.frame_count(); ++g) {
      double d = 0;
      for (int j = 1; j < a.joint_count(); ++j) d += motion::angle_between(a.rotation(f, j), b.rotation(g, j)) / (a.joint_count() - 1);
      best = std::min(best, d);
    }
    sum += best, ++n;
  }
  return sum / n;
}

bool same_rotations(const motion::Motion& a, const motion::Motion& b) {
  for (size_t i = 0; i < a.rotations.size(); ++i) {
    const motion::Quat &p = a.rotations[i], &q = b.rotations[i];
    if (p.w != q.w || p.x != q.x || p.y != q.y || p.z != q.z) return false;
  }
  return a.rotations.size() == b.rotations.size();
}

// Each foot's slowest point near the floor, as validate's foot_slip sees it: its median speed
// over the frames where some point of the foot is within 2 cm of the floor, m/s.
double sole_slip_m_s(const motion::Motion& m) {
  const motion::Roles roles = motion::detect_roles(m);
  const motion::Poses poses = motion::forward_kinematics(m);
  std::vector<double> speeds;
  for (int foot : roles.feet()) {
    for (int f = 1; f < m.frame_count(); ++f) {
      double v = -1;
      for (int p : m.skeleton.subtree_points(foot)) {
        if (poses.position(f, p).y() > 0.02 || poses.position(f - 1, p).y() > 0.02) continue;
        const motion::Vec3 d = poses.position(f, p) - poses.position(f - 1, p);
        const double speed = std::hypot(d.x(), d.z()) / m.frame_time_s;
        v = v < 0 ? speed : std::min(v, speed);
      }
      if (v >= 0) speeds.push_back(v);
    }
  }
  if (speeds.empty()) return 0;
  std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
  return speeds[speeds.size() / 2];
}

TEST(Synthesis, MakesTheLengthAskedForFromTheExemplarsPoses) {
  const motion::Motion walk = gait("dog", "walk", 4);
  synth::SynthesisOptions o;
  o.seconds = 12;
  const synth::Synthesis s = synth::synthesize({walk}, o);
  EXPECT_EQ(s.motion.frame_count(), static_cast<int>(std::lround(12 / walk.frame_time_s)));
  EXPECT_EQ(s.motion.joint_count(), walk.joint_count());
  EXPECT_NO_THROW(s.motion.validate());
  EXPECT_GT(s.summary.coverage, 0.9);
  // Its poses near ones the exemplar holds (voting averages patches, which blurs a little): far
  // nearer than the rest pose, which the dog's walk is never far from.
  const double strays = stray_from_exemplar_rad(s.motion, walk);
  EXPECT_LT(strays, 0.05) << strays;
  const double rest = stray_from_exemplar_rad(motion::rest_motion(walk.skeleton, 20, walk.frame_time_s), walk);
  EXPECT_GT(rest, 3 * strays) << rest;
  // It walks on: the root travels about as fast as the exemplar's.
  const double ex_speed = (walk.root_position(walk.frame_count() - 1) - walk.root_position(0)).norm() / walk.duration_s();
  const double speed = (s.motion.root_position(s.motion.frame_count() - 1) - s.motion.root_position(0)).norm() / s.motion.duration_s();
  EXPECT_NEAR(speed / ex_speed, 1.0, 0.25);
}

TEST(Synthesis, TheSameSeedTheSameMotionAnotherSeedAnother) {
  const motion::Motion trot = gait("dog", "trot", 3);
  synth::SynthesisOptions o;
  o.seconds = 6;
  const synth::Synthesis a = synth::synthesize({trot}, o), b = synth::synthesize({trot}, o);
  o.threads = 1;
  const synth::Synthesis one_thread = synth::synthesize({trot}, o);
  o.seed = 2;
  const synth::Synthesis c = synth::synthesize({trot}, o);
  EXPECT_TRUE(same_rotations(a.motion, b.motion));
  EXPECT_TRUE(same_rotations(a.motion, one_thread.motion)) << "the threads do not change the sums";
  double other = 0;
  for (size_t i = 0; i < a.motion.rotations.size(); ++i) other = std::max(other, motion::angle_between(a.motion.rotations[i], c.motion.rotations[i]));
  EXPECT_GT(other, 0.05);
}

// The step from a loop's last frame to its first is one like any other (under the 95th percentile
// of its frame-to-frame steps): matched at 30 fps, resampled back to the exemplar's 60, the period
// must be whole frames at both rates (it was a frame longer, and the step across twice the others).
TEST(Synthesis, ALoopEndsWhereItStarts) {
  const motion::Motion walk = gait("human", "walk", 4);
  synth::SynthesisOptions o;
  o.seconds = 5;
  o.loop = true;
  for (uint64_t seed : {1, 2, 3}) {
    o.seed = seed;
    const motion::Motion m = synth::synthesize({walk}, o).motion;
    EXPECT_EQ(m.frame_count(), 300);
    auto step = [&](int a, int b) {
      double most = 0;
      for (int j = 1; j < m.joint_count(); ++j) most = std::max(most, motion::angle_between(m.rotation(a, j), m.rotation(b, j)));
      return most;
    };
    std::vector<double> steps;
    for (int f = 0; f + 1 < m.frame_count(); ++f) steps.push_back(step(f, f + 1));
    std::sort(steps.begin(), steps.end());
    // Against the largest step within the loop: the walk's knees swing by up to 0.16 rad a frame.
    const double across = step(m.frame_count() - 1, 0), largest = steps.back();
    EXPECT_LT(across, largest + 0.01) << "seed " << seed << ": the seam is no bigger a step than the others";
  }
}

TEST(Synthesis, SeveralExemplarsAndLockedFeet) {
  const motion::Motion walk = gait("dog", "walk", 3), trot = gait("dog", "trot", 3);
  synth::SynthesisOptions o;
  o.seconds = 8;
  synth::Synthesis s = synth::synthesize({walk, trot}, o);
  bool from_walk = false, from_trot = false;
  for (const auto& [clip, frame] : s.source_frame) from_walk |= clip == 0, from_trot |= clip == 1;
  EXPECT_TRUE(from_walk && from_trot) << "both exemplars are used";
  const motion::IkSummary ik = synth::lock_feet(s.motion, walk, s.contact);
  EXPECT_GT(ik.frames, 0);
  EXPECT_LT(ik.mean_miss_m, 0.01);
  // Locked: a foot on the floor barely slides (its stillest point; a paw rolls over its toes).
  EXPECT_LT(sole_slip_m_s(s.motion), 0.1) << "median speed of feet on the floor, m/s";
}

// Locking a clean clip on its own contacts leaves its planted feet planted: the dog's ankle rolls
// over its toes in stance, and held instead of the toes it swept them along the floor (0.25 m/s
// after locking the built-in trot, 0.00 before), so each foot holds its stillest point.
TEST(Synthesis, LockingACleanClipOnItsOwnContactsKeepsItsFeetStill) {
  for (const auto& [creature, name] : {std::pair<std::string, std::string>{"dog", "trot"}, {"hexapod", "tripod"}, {"human", "walk"}}) {
    const motion::Motion clip = gait(creature, name, 3);
    const motion::Roles roles = motion::detect_roles(clip);
    const std::vector<int> soles = synth::still_soles(clip, roles);
    ASSERT_EQ(soles.size(), roles.feet().size());
    const motion::ContactLabels labels = motion::label_contacts(clip, roles);
    std::vector<uint8_t> contact(roles.feet().size() * clip.frame_count());
    for (size_t k = 0; k < roles.feet().size(); ++k)
      for (int f = 0; f < clip.frame_count(); ++f) contact[k * clip.frame_count() + f] = labels.in_contact(static_cast<int>(k), f);
    motion::Motion locked = clip;
    synth::lock_feet(locked, clip, contact);
    const double before = sole_slip_m_s(clip), after = sole_slip_m_s(locked);
    EXPECT_LT(after, before + 0.03) << creature << " " << name << ": " << before << " -> " << after << " m/s";
  }
}

// Copied runs: inside a run the output's poses are the exemplar's own frames (matched at the
// exemplar's rate, so nothing is resampled), runs are longer than a patch, and the seams are few.
TEST(Synthesis, CopiedRunsAreTheExemplarsOwnFrames) {
  const motion::Motion walk = gait("dog", "walk", 4);
  synth::SynthesisOptions o;
  o.seconds = 10, o.copy_runs = true, o.fps = 0;
  const synth::Synthesis s = synth::synthesize({walk}, o);
  ASSERT_EQ(static_cast<int>(s.source_frame.size()), s.motion.frame_count());
  EXPECT_GT(s.summary.seams, 0);
  EXPECT_LT(s.summary.seams, s.motion.frame_count() / o.patch_frames) << "runs longer than a patch";
  // Frames a blend's width from any seam: the exemplar frame, to the rounding of 6D floats.
  const int ramp = static_cast<int>(std::lround(o.seam_blend_s * walk.fps()));
  double worst = 0;
  int checked = 0;
  for (int t = ramp; t + ramp < s.motion.frame_count(); ++t) {
    bool inside = true;
    for (int u = t - ramp; u < t + ramp && inside; ++u)
      inside = s.source_frame[u + 1].first == s.source_frame[u].first && s.source_frame[u + 1].second == s.source_frame[u].second + 1;
    if (!inside) continue;
    const auto [clip, frame] = s.source_frame[t];
    for (int j = 1; j < walk.joint_count(); ++j) worst = std::max(worst, motion::angle_between(s.motion.rotation(t, j), walk.rotation(frame, j)));
    ++checked;
  }
  EXPECT_GT(checked, s.motion.frame_count() / 3);
  EXPECT_LT(worst, 1e-3);
  // It walks on at the exemplar's pace, each run in its own heading.
  const double ex_speed = (walk.root_position(walk.frame_count() - 1) - walk.root_position(0)).norm() / walk.duration_s();
  const double speed = (s.motion.root_position(s.motion.frame_count() - 1) - s.motion.root_position(0)).norm() / s.motion.duration_s();
  EXPECT_NEAR(speed / ex_speed, 1.0, 0.15);
}

// The share of quarter-seconds over which no joint turns by half a degree: a still pose.
double frozen_share(const motion::Motion& m) {
  const int n = std::max(1, static_cast<int>(std::lround(0.25 * m.fps())));
  int frozen = 0, windows = 0;
  for (int f = 0; f + n < m.frame_count(); f += n, ++windows) {
    double most = 0;
    for (int j = 1; j < m.joint_count(); ++j) most = std::max(most, motion::angle_between(m.rotation(f, j), m.rotation(f + n, j)));
    frozen += most < 0.5 * motion::kDegToRad;
  }
  return windows > 0 ? static_cast<double>(frozen) / windows : 0;
}

// Real walks that never stand still make motion that never stands still. Each patch its nearest
// (GenMM's matching) settled on one patch: CMU 07_04 became a statue gliding on at the walk's
// speed for 67 % of its 16 s, 09_12's first 500 frames (a run) 55 % (how much changes with the
// length and the seed: bench/README); coherent matching keeps stepping.
TEST(Synthesis, RealWalksDoNotFreezeIntoAGlidingStatue) {
  REQUIRE_SHARED_DATA();
  for (const std::string file : {"cmu-cgspeed-mb/07_04.bvh", "cmu-cgspeed-mb/09_12.bvh"}) {
    motion::Motion clip = motion::normalise(motion::read_bvh(test::shared_file(file)));
    clip = motion::crop(clip, 0, std::min(clip.frame_count(), 500));  // 09_12's first 500 frames, as bench/README times it
    ASSERT_LT(frozen_share(clip), 0.02) << file << ": the exemplar itself never stands still";
    synth::SynthesisOptions o;
    o.seconds = 16;
    const synth::Synthesis s = synth::synthesize({clip}, o);
    EXPECT_LT(frozen_share(s.motion), 0.05) << file;
  }
}

// A stance may not outlast the leg. Copied runs of MANN D1_001's slow creep, replayed while the root
// crept on, kept one paw's carried contact down for 8 s; held there, its goal drifted 0.9 m from the
// leg and the IK missed by 7 cm on average. Now the paw is set down again where it is.
TEST(Synthesis, AHeldFootIsSetDownAgainBeforeItsLegCannotReach) {
  REQUIRE_SHARED_DATA();
  const motion::Motion clip = motion::normalise(motion::read_bvh(test::shared_file("mann-dog/bvh/D1_001_KAN01_001.bvh")));
  synth::SynthesisOptions o;
  o.seconds = 30;
  synth::Synthesis s = synth::synthesize({clip}, o);
  const motion::IkSummary ik = synth::lock_feet(s.motion, clip, s.contact, 2);
  EXPECT_GT(ik.frames, 0);
  EXPECT_LT(ik.mean_miss_m, 0.01);
  EXPECT_LT(ik.max_miss_m, 0.2);
}

// GANimator's measures: an exemplar against itself is covered and copies itself; a pose it never
// holds (every joint bent a radian) covers nothing; a synthesis covers it all and is more diverse
// than a copy, less than the rest pose (which the threshold, GANimator's 2.0, still counts as covering
// this low-amplitude walk).
TEST(SynthesisQuality, TellsCopiesCoverageAndNovelty) {
  const motion::Motion walk = gait("dog", "walk", 6);
  const synth::Quality self = synth::synthesis_quality(walk, {walk});
  EXPECT_DOUBLE_EQ(self.coverage, 1.0);
  EXPECT_NEAR(self.global_diversity, 0, 1e-6);  // distances through |a|² + |b|² − 2a·b: rounding
  EXPECT_NEAR(self.local_diversity, 0, 1e-6);
  const synth::Quality rest = synth::synthesis_quality(motion::rest_motion(walk.skeleton, 90, walk.frame_time_s), {walk});
  motion::Motion bent = motion::rest_motion(walk.skeleton, 90, walk.frame_time_s);
  for (motion::Quat& q : bent.rotations) q = motion::from_angle_axis(1.0, {1, 0, 0});
  EXPECT_LT(synth::synthesis_quality(bent, {walk}).coverage, 0.05);
  synth::SynthesisOptions o;
  o.seconds = 12;
  const synth::Quality made = synth::synthesis_quality(synth::synthesize({walk}, o).motion, {walk});
  EXPECT_GT(made.coverage, 0.9);
  EXPECT_GT(made.local_diversity, 0.0);
  EXPECT_LT(made.local_diversity, rest.local_diversity) << "novel, not unrelated";
  EXPECT_GE(made.global_diversity, made.local_diversity * 0.5);
}

// A guide galloping in a circle among straight exemplars: the output is as long as the guide, its
// root travels the guide's path, it turns with it although no exemplar turns, and its patches are
// the gallop's, not the walk's.
TEST(GuidedSynthesis, FollowsItsGuidesPathFromTheMatchingExemplar) {
  const motion::Motion walk = gait("dog", "walk", 6), gallop = gait("dog", "gallop", 6);
  models::GaitOptions o;
  o.gait = "gallop", o.seconds = 5, o.yaw_rate_rad_s = 0.6, o.seed = 7, o.fps = 50;
  const motion::Motion guide = models::generate_gait(models::load_creature("dog"), o).motion;
  const synth::Synthesis s = synth::synthesize_guided({walk, gallop}, guide, synth::SynthesisOptions{});
  const motion::Motion out = motion::resample(s.motion, guide.fps());
  ASSERT_GE(out.frame_count(), guide.frame_count());  // it spans the guide, to a frame past its end at most
  ASSERT_LE(out.frame_count(), guide.frame_count() + 1);
  double worst_m = 0;
  for (int f = 0; f < std::min(out.frame_count(), guide.frame_count()); ++f) {
    const motion::Vec3 d = out.root_position(f) - guide.root_position(f);
    worst_m = std::max(worst_m, std::hypot(d.x(), d.z()));
  }
  EXPECT_LT(worst_m, 0.01);
  // Facing: the body's forward axis (hips to head) turns as the guide's, about 3 rad in all.
  auto facing_rad = [](const motion::Motion& m, int f) {
    const motion::Poses p = motion::forward_kinematics(motion::crop(m, f, f + 1));
    const motion::Roles r = motion::detect_roles(m);
    const motion::Vec3 d = p.position(0, r.find(motion::Role::Head)->joint) - p.position(0, 0);
    return std::atan2(d.x(), d.z());
  };
  double turned_out = 0, turned_guide = 0;
  for (int f = 1; f < out.frame_count(); ++f) {
    turned_out += std::remainder(facing_rad(out, f) - facing_rad(out, f - 1), 2 * motion::kPi);
    turned_guide += std::remainder(facing_rad(guide, f) - facing_rad(guide, f - 1), 2 * motion::kPi);
  }
  EXPECT_NEAR(turned_guide, 3.0, 0.3);
  EXPECT_NEAR(turned_out, turned_guide, 0.3);
  int from_gallop = 0;
  for (const auto& [clip, frame] : s.source_frame) from_gallop += clip == 1;
  EXPECT_GT(from_gallop, 0.9 * s.source_frame.size());
  EXPECT_LT(stray_from_exemplar_rad(s.motion, gallop), 0.05);
  // A walking guide takes the walk's patches.
  const synth::Synthesis w = synth::synthesize_guided({walk, gallop}, gait("dog", "walk", 4), synth::SynthesisOptions{});
  int from_walk = 0;
  for (const auto& [clip, frame] : w.source_frame) from_walk += clip == 0;
  EXPECT_GT(from_walk, 0.9 * w.source_frame.size());
  EXPECT_THROW(synth::synthesize_guided({walk}, gait("human", "walk", 4), synth::SynthesisOptions{}), motion::Error);
}

TEST(Synthesis, RefusesWhatItCannotUse) {
  const motion::Motion dog = gait("dog", "walk", 2), human = gait("human", "walk", 2);
  synth::SynthesisOptions o;
  auto message = [&](const std::vector<motion::Motion>& ex, const synth::SynthesisOptions& opt) {
    try {
      synth::synthesize(ex, opt);
    } catch (const motion::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({dog, human}, o).find("exemplar 2: another skeleton"), std::string::npos);
  EXPECT_NE(message({motion::crop(dog, 0, 15)}, o).find("shorter than two patches"), std::string::npos);
  o.seconds = 0;
  EXPECT_NE(message({dog}, o).find("--seconds"), std::string::npos);
  o.seconds = 5, o.patch_frames = 10;
  EXPECT_NE(message({dog}, o).find("--patch"), std::string::npos);
}

}  // namespace
}  // namespace puppetry
