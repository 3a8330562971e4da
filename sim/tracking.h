// Forward PD tracking: the creature's actuators chase the motion's joint angles under physics.
// With the assist, a harness on every body pulls the root onto the reference and its effort says
// how much help the motion needs; without it, the rollout says whether the creature stays up.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "motion/contacts.h"
#include "sim/model.h"

namespace puppetry::sim {

struct TrackingOptions {
  bool assist = false;
  double assist_hz = 2.0;           // natural frequency of the harness's pull on the root
  double max_root_error = 0.5;      // × leg length: further from the reference root ends the rollout
  double max_tilt_rad = 1.0;        // root orientation error that ends the rollout
  // Balance from the legs, not from outside: the root's error becomes forces (and, for flat soles,
  // moments) the touching soles push with, mapped to joint torques through the legs' Jacobians
  // (virtual model control).
  bool balance = true;
  double balance_hz = 1.5;
  // With contact labels: the servo gains of a leg whose foot is in the air, × this (damping × its
  // square root). A swinging leg carries no load, so a stiff servo puts the foot where the motion
  // does; stance legs keep the compliance that absorbs the motion's small mismatches with the floor.
  // Capped per hinge at the MJCF generator's stability margin (stiffness × step² ≤ inertia / 4).
  double swing_stiffness = 4.0;
  // … and its targets this far ahead of the motion: what is left of the stiff servo's lag. Without
  // it the dog's walk fell after 2.3 s; with 5 to 15 ms it walked its whole 6 s.
  double swing_lead_s = 0.01;
};

struct TrackingTrace {
  int frames = 0;
  int survived_frames = 0;          // frames tracked before a termination (all of them when none)
  std::string failure;              // why it ended early ("" when it did not)
  double weight_n = 0;
  std::vector<double> tracking_error_m;   // per frame: mean distance of the bodies from the reference
  std::vector<double> root_error_m;       // per frame: distance of the root from the reference's
  std::vector<double> tilt_rad;           // per frame: root orientation error
  std::vector<double> assist_force_n;     // per frame: |net force of the assist harness| (0 without assist)
  std::vector<double> assist_moment_nm;   // per frame: |its net moment about the root|
  int feet = 0;
  std::vector<uint8_t> sole_contact;      // [frame * feet + foot]: the sole pushes on the floor with over 2% of m·g
  double steps_per_second = 0;            // simulation speed of this rollout (wall clock)
  // Every per-frame trace at `frames` entries (soles: × feet), all zero.
  void reset(int frames, int feet);
};

// What one frame of a rollout looks like against the reference.
struct FrameCheck {
  double tracking_error_m = 0;  // mean distance of the bodies from the reference
  double root_error_m = 0;
  double tilt_rad = 0;
  std::string failure;          // a termination rule it breaks ("" when none; never set with the assist)
};

// A moment of a rollout to carry on from exactly as if it had never stopped: the state, and the
// inputs of the step that led to it (the controller reads what MuJoCo computed before that step:
// contacts, positions). A whole mjData would be megabytes, mostly its stack.
struct RolloutPoint {
  std::vector<double> before;  // time, qpos, qvel, act, warm start, ctrl, qfrc_applied, xfrc_applied; empty at the start
  std::vector<double> after;   // time, qpos, qvel, act, warm start
};

// The controller and its physics one frame at a time, so that a search can branch a rollout (save
// and restore states, shift the servo targets). track() runs it once. Not thread-safe: it
// schedules gains on its own copy of the model; give each thread a Tracker.
class Tracker {
 public:
  // Arguments as for track(), which are kept by reference and must outlive the Tracker.
  Tracker(const Creature& creature, const motion::Motion& motion, const TrackingOptions& options,
          const std::vector<double>* feed_forward, const motion::ContactLabels* contacts);
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;
  const mjModel* model() const;
  int frames() const;
  int feet() const;
  int substeps() const;  // physics steps per frame
  double weight_n() const;
  double leg_length_m() const;  // the root's height in the first frame: the length scale
  // A state on the reference at frame 0.
  DataPtr start();
  // Frame f → f + 1. `target_offset_rad` (one per actuator, may be null) shifts the servo targets.
  void advance(mjData* d, int f, const double* target_offset_rad = nullptr);
  // `d` just after this tracker's last advance() of it (or its start()), to resume later: what
  // follows a resume is what would have followed then.
  RolloutPoint save(const mjData* d) const;
  void resume(const RolloutPoint& point, mjData* d) const;
  // The assist's net force and moment in the last step (zero without the assist).
  double assist_force_n() const;
  double assist_moment_nm() const;
  // `d` at frame g against the reference; `sole_contact` (feet entries, may be null) gets which
  // soles push on the floor.
  FrameCheck check(const mjData* d, int g, uint8_t* sole_contact = nullptr);
  // How the servo targets of frame g change (map[actuator * 6 + k], radians per meter or radian)
  // to move the body by a small twist (k: x, y, z, then turns about x, y, z through the root;
  // world) while the feet on the floor stay where they are.
  void body_shift_map(int g, double* map);
  // How the servo targets of frame g change (map[actuator * 3 + k], radians per meter) to put the
  // feet in the air (by the contact labels) further along world x, y or z (k = 0, 1, 2): where
  // the next step lands. All zero without labels.
  void step_map(int g, double* map);
  // The reference's state at frame g (qpos nq, qvel nv).
  const double* reference_qpos(int g) const;
  const double* reference_qvel(int g) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// How far frame g of a rollout is from the motion, in leg lengths and radians: the bodies'
// distance, the root's tilt and the root's velocity (a state moving off the motion falls later).
// What the search and the predictive controller minimise.
double off_motion_cost(const Tracker& t, const mjData* d, int g, const FrameCheck& check);

// `feed_forward` (may be null): hinge torques per frame from inverse_dynamics, added to the PD.
// `contacts` (may be null): the motion's contact labels, one foot per sole of the creature, in
// order; they schedule the swing legs' servo gains.
TrackingTrace track(const Creature& creature, const motion::Motion& motion, const TrackingOptions& options = {},
                    const std::vector<double>* feed_forward = nullptr, const motion::ContactLabels* contacts = nullptr);

}  // namespace puppetry::sim
