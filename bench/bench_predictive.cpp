// The unassisted rollout's controllers side by side on clean clips: plain tracking (the servos,
// the precomputed inverse dynamics and the legs' balance) against predictive sampling over it
// (sim/predictive.h), as validate runs them. Prints frames kept up and wall time per clip. A timed
// CLI run:
//   bench_predictive [--samples N] [--horizon S] [--replan S] [--shift M] [--turn RAD] [--step M]
//                    [--settled C] [--budget X] [--seed N] [--threads N] [--max-root LEGS] [--capsule-soles]
//                    [--no-balance] [--balance-hz HZ] [--swing-lead S] [--swing-stiffness X]
//                    [--own-labels] [--no-shift] [--plain-only] [--trace EVERY] CLIP...
// CLIP: creature:gait[:yaw_deg_s] (a 6 s built-in gait) or a BVH path. The corrected rollout
// stands on every sole near the floor, as in validate (--own-labels: on the labelled ones only);
// --trace prints it every EVERY frames (--plain-only: plain tracking alone, and its trace). Both
// track the clip moved over its feet as validate does (validate::rollout_reference; --no-shift:
// the clip as it is).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/normalise.h"
#include "sim/dynamics.h"
#include "sim/predictive.h"
#include "sim/replay.h"
#include "sim/support.h"
#include "sim/tracking.h"
#include "validate/plausibility.h"
#include "validate/subject.h"

using namespace puppetry;

namespace {

validate::Subject subject_named(const std::string& clip) {
  if (clip.find(".bvh") != std::string::npos) return validate::subject_of(motion::normalise(motion::read_bvh(clip)), "", clip);
  const size_t a = clip.find(':'), b = clip.find(':', a + 1);
  const std::string creature = clip.substr(0, a), gait = clip.substr(a + 1, b == std::string::npos ? b : b - a - 1);
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = 6;
  if (b != std::string::npos) o.yaw_rate_rad_s = std::atof(clip.c_str() + b + 1) * M_PI / 180;
  return validate::subject_of(models::generate_gait(models::load_creature(creature), o).motion, creature, gait);
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  sim::PredictiveOptions po;
  std::vector<std::string> clips;
  bool box_soles = true, support = true, shift = true, plain_only = false;
  int trace_every = 0;
  sim::TrackingOptions to;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--samples" && i + 1 < argc) po.samples = std::atoi(argv[++i]);
    else if (a == "--horizon" && i + 1 < argc) po.horizon_s = std::atof(argv[++i]);
    else if (a == "--replan" && i + 1 < argc) po.replan_s = std::atof(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) po.threads = std::atoi(argv[++i]);
    else if (a == "--shift" && i + 1 < argc) po.shift_m = std::atof(argv[++i]);
    else if (a == "--turn" && i + 1 < argc) po.turn_rad = std::atof(argv[++i]);
    else if (a == "--step" && i + 1 < argc) po.step_m = std::atof(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) po.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--capsule-soles") box_soles = false;
    else if (a == "--trace" && i + 1 < argc) trace_every = std::atoi(argv[++i]);
    else if (a == "--own-labels") support = false;
    else if (a == "--no-shift") shift = false;
    else if (a == "--plain-only") plain_only = true;
    else if (a == "--settled" && i + 1 < argc) po.settled_cost = std::atof(argv[++i]);
    else if (a == "--budget" && i + 1 < argc) po.budget = std::atof(argv[++i]);
    else if (a == "--max-root" && i + 1 < argc) to.max_root_error = std::atof(argv[++i]);
    else if (a == "--no-balance") to.balance = false;
    else if (a == "--swing-lead" && i + 1 < argc) to.swing_lead_s = std::atof(argv[++i]);
    else if (a == "--swing-stiffness" && i + 1 < argc) to.swing_stiffness = std::atof(argv[++i]);
    else if (a == "--balance-hz" && i + 1 < argc) to.balance_hz = std::atof(argv[++i]);
    else if (a[0] == '-') return std::fprintf(stderr, "bench_predictive: unknown option %s\n", a.c_str()), 2;
    else clips.push_back(a);
  }
  std::printf("| clip | frames | plain: kept up | s | predictive: kept up | s | fell because |\n|---|---|---|---|---|---|---|\n");
  for (const std::string& clip : clips) {
    const validate::Subject s = subject_named(clip);
    models::MjcfOptions mo;
    mo.self_collision = false;
    mo.box_soles = box_soles;
    const sim::Creature model = sim::Creature::build(s.spec, mo);
    motion::ContactLabels labels = motion::label_contacts(s.motion, s.roles);
    const sim::InverseDynamicsTrace clip_id = sim::inverse_dynamics(model, s.motion, labels);
    std::optional<validate::RolloutReference> ref;
    if (shift) ref = validate::rollout_reference(model, s.motion, labels, clip_id);
    const motion::Motion& tracked = ref ? ref->shift.motion : s.motion;
    const sim::InverseDynamicsTrace& id = ref ? ref->id : clip_id;
    auto t0 = std::chrono::steady_clock::now();
    const sim::TrackingTrace plain = sim::track(model, tracked, to, &id.hinge_torque_nm, &labels);
    auto print_trace = [&](const sim::TrackingTrace& t) {
      for (int f = 0; trace_every > 0 && f < t.survived_frames; f += trace_every) {
        std::printf("  %d root %.3f tilt %.3f err %.3f soles ", f, t.root_error_m[f], t.tilt_rad[f], t.tracking_error_m[f]);
        for (int k = 0; k < t.feet; ++k) std::printf("%d%d ", t.sole_contact[static_cast<size_t>(f) * t.feet + k], labels.in_contact(k, f) ? 1 : 0);
        std::printf("\n");
      }
    };
    if (plain_only) {
      std::printf("| %s | %d | %d | %.2f | | | %s | |\n", clip.c_str(), plain.frames, plain.survived_frames, since(t0), plain.failure.c_str());
      print_trace(plain);
      std::fflush(stdout);
      continue;
    }
    // The corrected rollout's soles and feed-forward: in the plain column's time, as they always were.
    const motion::ContactLabels support_labels = sim::support_labels(labels, sim::kinematic_replay(model, tracked), 0.03);
    const sim::InverseDynamicsTrace support_id = sim::inverse_dynamics(model, tracked, support_labels);
    const double plain_s = since(t0);
    t0 = std::chrono::steady_clock::now();
    const sim::PredictiveSummary p = sim::predictive_tracking(model, tracked, to, support ? &support_id.hinge_torque_nm : &id.hinge_torque_nm,
                                                                 support ? &support_labels : &labels, po);
    std::printf("| %s | %d | %d | %.2f | %d | %.2f | %s | %ld rollouts, %d back |\n", clip.c_str(), plain.frames, plain.survived_frames, plain_s,
                p.trace.survived_frames, since(t0), p.trace.failure.c_str(), p.rollouts, p.backtracks);
    print_trace(p.trace);
    std::fflush(stdout);
  }
  return 0;
}
