#include "transfer/gait_transfer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "metrics/phase.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "motion/stats.h"
#include "transfer/analysis.h"
#include "transfer/foot_lock.h"
#include "transfer/retarget.h"

namespace puppetry::transfer {

namespace {

constexpr double kG = 9.81;
enum Activity { kIdle, kSit, kStep };

}  // namespace

std::vector<GaitSpan> gait_spans(const motion::Motion& m, const Body& sb, double min_span_s) {
  const int F = m.frame_count();
  const double dt = m.frame_time_s, L = sb.leg_length_m;
  const motion::ContactLabels labels = motion::label_contacts(m, sb.roles);
  const motion::Poses poses = motion::forward_kinematics(m);
  const std::vector<motion::Vec3> path = smoothed_path(m, 1.0);
  const std::vector<double> yaw = heading_yaw_rad(m, sb.roles, poses, 1.0);
  const int K = static_cast<int>(labels.feet.size());
  const std::vector<metrics::FootPlace> places =
      metrics::foot_places(motion::rest_motion(sb.skeleton, 1, dt), sb.roles, labels.feet);
  int reference = 0;  // the left hindmost foot, else the hindmost
  for (int k = 0; k < K; ++k) {
    const auto key = [&](int i) { return std::make_pair(places[i].side != 0, places[i].rank_from_back); };
    if (key(k) < key(reference)) reference = k;
  }
  // Per frame: stepping when a foot touches down within a stride's reach (0.75 s) either side, or
  // the body travels faster than a slow walk; sitting when the root is low and nothing steps.
  std::vector<int> touch(F, 0);
  for (int k = 0; k < K; ++k) {
    for (int f = 1; f < F; ++f) touch[f] += labels.in_contact(k, f) && !labels.in_contact(k, f - 1);
  }
  const int reach = std::max(1, static_cast<int>(std::lround(0.75 / dt)));
  std::vector<int> activity(F, kIdle);
  for (int f = 0; f < F; ++f) {
    int near = 0;
    for (int g = std::max(0, f - reach); g <= std::min(F - 1, f + reach); ++g) near += touch[g];
    const int a = std::max(0, f - reach / 2), b = std::min(F - 1, f + reach / 2);
    const double v = (path[b] - path[a]).norm() / std::max(dt, (b - a) * dt);
    const double froude = v * v / (kG * L);
    if (near >= 2 || froude > 0.02) activity[f] = kStep;
    else if (poses.position(f, 0).y() < 0.6 * L) activity[f] = kSit;
  }
  // Runs, the short ones folded into the run before them (or after, at the start).
  struct Run { int begin, end, activity; };
  std::vector<Run> runs;
  for (int f = 0; f < F; ++f) {
    if (runs.empty() || runs.back().activity != activity[f]) runs.push_back({f, f + 1, activity[f]});
    else runs.back().end = f + 1;
  }
  const int shortest = static_cast<int>(std::lround(min_span_s / dt));
  for (bool merged = true; merged && runs.size() > 1;) {
    merged = false;
    for (size_t i = 0; i < runs.size(); ++i) {
      if (runs[i].end - runs[i].begin >= shortest) continue;
      const size_t into = i > 0 ? i - 1 : i + 1;
      runs[into].begin = std::min(runs[into].begin, runs[i].begin), runs[into].end = std::max(runs[into].end, runs[i].end);
      runs.erase(runs.begin() + static_cast<long>(i));
      merged = true;
      break;
    }
    for (size_t i = 1; i < runs.size(); ++i) {
      if (runs[i].activity == runs[i - 1].activity) runs[i - 1].end = runs[i].end, runs.erase(runs.begin() + static_cast<long>(i--));
    }
  }
  std::vector<GaitSpan> spans;
  for (const Run& r : runs) {
    GaitSpan s;
    s.begin = r.begin, s.end = r.end;
    s.stepping = r.activity == kStep;
    s.gait_class = r.activity == kStep ? models::GaitClass::Walk : r.activity == kSit ? models::GaitClass::Sit : models::GaitClass::Idle;
    const double span_s = std::max(dt, (r.end - 1 - r.begin) * dt);
    s.speed_m_s = r.end - r.begin > 1 ? path_speed_m_s(motion::crop(m, r.begin, r.end)) : 0;
    s.froude = s.speed_m_s * s.speed_m_s / (kG * L);
    s.yaw_rate_rad_s = (yaw[r.end - 1] - yaw[r.begin]) / span_s;
    double hz = 0, duty = 0;
    int measured = 0;
    for (int k = 0; k < K; ++k) {
      int first = -1, last = -1, n = 0, down = 0;
      for (int f = std::max(1, r.begin); f < r.end; ++f) {
        down += labels.in_contact(k, f);
        if (labels.in_contact(k, f) && !labels.in_contact(k, f - 1)) last = f, first = first < 0 ? f : first, ++n;
      }
      duty += static_cast<double>(down) / std::max(1, r.end - r.begin) / std::max(1, K);
      if (n >= 2) hz += (n - 1) / ((last - first) * dt), ++measured;
    }
    s.stride_hz = measured ? hz / measured : 0;
    for (int f = std::max(1, r.begin); f < r.end && K > 0; ++f) {
      const bool down = labels.in_contact(reference, f), was = labels.in_contact(reference, f - 1);
      if (down && !was && s.first_touchdown_s < 0) s.first_touchdown_s = (f - r.begin) * dt;
      if (!down && was && s.first_liftoff_s < 0) s.first_liftoff_s = (f - r.begin) * dt;
    }
    s.duty_factor = duty;
    spans.push_back(s);
  }
  return spans;
}

RetargetResult retarget_gait(const motion::Motion& source, const Body& sb, const Body& tb, const RetargetOptions& o) {
  if (!tb.creature) {
    throw motion::Error("retarget --method gait: the target '" + tb.name +
                        "' has no body plan to drive its gait generator; give a built-in creature or a body plan (.toml)");
  }
  const models::Creature& creature = *tb.creature;
  RetargetResult result;
  RetargetSummary& sum = result.summary;
  sum.method = "gait";
  const double s = tb.leg_length_m / sb.leg_length_m, k = o.froude_time ? std::sqrt(s) : 1.0;
  sum.length_scale = s, sum.time_scale = k;
  sum.source_froude = std::pow(path_speed_m_s(source), 2) / (kG * sb.leg_length_m);
  const double fps = o.fps > 0 ? o.fps : source.fps();
  const std::vector<GaitSpan> spans = gait_spans(source, sb);
  const double overlap_s = 0.25;
  motion::Motion out;
  double phase = 0;
  models::GaitClass previous = models::GaitClass::Idle;
  for (size_t i = 0; i < spans.size(); ++i) {
    const GaitSpan& sp = spans[i];
    models::GaitOptions g;
    const models::GaitSpec* spec = nullptr;
    if (sp.stepping) {
      spec = &gait_for(creature.plan.kind, sp.froude, sp.duty_factor >= kWalkingDutyFactor);
      g.froude = std::clamp(o.froude_time ? sp.froude : sp.froude * s, 0.01, 10.0);
      if (sp.stride_hz > 0) g.stride_hz = std::clamp(sp.stride_hz / k, 0.1, 20.0);  // f·√L similarity when time is scaled
      if (sp.duty_factor > 0) g.duty_factor = std::clamp(sp.duty_factor, 0.2, 0.9);
      g.yaw_rate_rad_s = std::clamp(sp.yaw_rate_rad_s / k, -motion::kPi, motion::kPi);
      g.start = i > 0 && !spans[i - 1].stepping;
      g.stop = i + 1 < spans.size() && !spans[i + 1].stepping;
      // In phase with the source: its reference foot lands when the target's left hind does.
      if (previous == spec->gait_class) g.phase = phase;
      else if (!std::isnan(g.stride_hz) && sp.first_touchdown_s >= 0) g.phase = -g.stride_hz * sp.first_touchdown_s * k;
      // Lift-off comes a duty factor after touchdown: a span that starts mid-stance is placed by it.
      else if (!std::isnan(g.stride_hz) && sp.first_liftoff_s >= 0)
        g.phase = (std::isnan(g.duty_factor) ? spec->duty_factor : g.duty_factor) - g.stride_hz * sp.first_liftoff_s * k;
    } else {
      const std::string want = sp.gait_class == models::GaitClass::Sit ? "sit" : "idle";
      for (const models::GaitSpec& cand : models::gaits_for(creature.plan.kind)) {
        if (cand.name == want) spec = &cand;
      }
      if (!spec) spec = &models::find_gait(creature.plan.kind, "idle");
    }
    g.gait = spec->name;
    const double span_s = (sp.end - sp.begin) * source.frame_time_s * k;
    g.seconds = span_s + (i + 1 < spans.size() ? overlap_s : 0);
    g.fps = fps;
    g.seed = o.seed + i;
    models::GaitResult gr = models::generate_gait(creature, g);
    if (sp.stepping) phase = g.phase + gr.summary.stride_hz * span_s, previous = spec->gait_class;
    else previous = models::GaitClass::Idle;
    char line[160];
    std::snprintf(line, sizeof line, "%.2f-%.2f s %s: Fr %.3f, %.2f Hz, duty %.2f, turning %.0f deg/s", sp.begin * source.frame_time_s * k,
                  sp.end * source.frame_time_s * k, spec->name.c_str(), gr.summary.froude, gr.summary.stride_hz,
                  gr.summary.duty_factor, gr.summary.yaw_rate_rad_s * motion::kRadToDeg);
    sum.spans.push_back(line);
    if (sum.pattern.empty() && sp.stepping) sum.pattern = spec->name;
    if (i == 0) {
      out = std::move(gr.motion);
      continue;
    }
    // Place the span where the clip so far stands at its start (overlap before its end), facing as it faces.
    const int n = std::min(out.frame_count() - 1, static_cast<int>(std::lround(overlap_s * fps)));
    const int at = out.frame_count() - 1 - n;
    const motion::Poses here = motion::forward_kinematics(motion::crop(out, at, at + 1));
    const motion::Poses there = motion::forward_kinematics(motion::crop(gr.motion, 0, 1));
    const double turn = facing_yaw_rad(out.skeleton, tb.roles, here.positions.data()).value_or(0) -
                        facing_yaw_rad(out.skeleton, tb.roles, there.positions.data()).value_or(0);
    motion::Motion next = motion::rotate_about_up(gr.motion, turn);
    motion::Vec3 shift = out.root_position(at) - next.root_position(0);
    shift.y() = 0;
    next = motion::translate(next, shift);
    // Cross-fade the overlap, then append the rest.
    for (int f = 0; f <= n && f < next.frame_count(); ++f) {
      const double u = (f + 1.0) / (n + 2.0), w = u * u * (3 - 2 * u);
      for (int j = 0; j < out.joint_count(); ++j) {
        out.rotation(at + f, j) = motion::slerp(out.rotation(at + f, j), next.rotation(f, j), w);
        out.translation(at + f, j) = (1 - w) * out.translation(at + f, j) + w * next.translation(f, j);
      }
    }
    if (next.frame_count() > n + 1) out = motion::concatenate(out, motion::crop(next, n + 1, next.frame_count()));
  }
  // The generator plants its feet; the seams between spans are where locking has work to do.
  const std::vector<int> feet = tb.roles.feet();
  if (spans.size() > 1) {
    FootGoals goals = own_contact_goals(out, tb);
    lock_stances(goals, std::max(1, static_cast<int>(std::lround(0.12 * fps))));
    ReachOptions reach;
    reach.iterations = o.ik_iterations, reach.threads = o.threads;
    reach.ranges = tb.joint_ranges;
    const motion::IkSummary ik = reach_goals(out, goals, reach);
    sum.ik_mean_miss_m = ik.mean_miss_m, sum.ik_max_miss_m = ik.max_miss_m;
  }
  const motion::ContactLabels final_labels = motion::label_contacts(out, tb.roles);
  for (size_t i = 0; i < feet.size(); ++i) {
    FootReport fr;
    fr.target = tb.skeleton.joints[feet[i]].name;
    fr.driver = "generator";
    fr.stances = final_labels.stance_count(static_cast<int>(i));
    fr.duty_factor = final_labels.duty_factor(static_cast<int>(i));
    sum.feet.push_back(fr);
  }
  sum.frames = out.frame_count(), sum.fps = fps, sum.seconds = out.duration_s();
  result.motion = std::move(out);
  return result;
}

}  // namespace puppetry::transfer
