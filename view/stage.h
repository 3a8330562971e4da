// What a view shows: a clip on its creature's MuJoCo body (the kinematic target), that body
// simulated tracking it, and optionally the source clip on its own body beside it. The viewer and
// the offscreen renderer both read a Stage; neither needs OpenGL to build one.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "motion/contacts.h"
#include "sim/dynamics.h"
#include "sim/model.h"
#include "sim/tracking.h"
#include "validate/subject.h"

namespace puppetry::view {

// One clip on one body. Layouts: qpos [frame * nq], com_m [frame * 3], in MuJoCo's world (Z up,
// meters).
struct Figure {
  validate::Subject subject;
  sim::Creature creature;        // as the validation builds it (no self-collision), checkered floor
  motion::ContactLabels labels;  // one foot per sole of the creature, in order
  std::vector<double> qpos;      // the clip on the model: the kinematic target
  std::vector<double> com_m;     // the target's centre of mass
  sim::InverseDynamicsTrace dynamics;  // with the labels: the ZMP, the support polygon
  // What the rollouts track, as validate's do (validate::rollout_reference): the clip moved over
  // its feet where it needed it, and that motion's feed-forward.
  motion::Motion tracked;
  std::vector<double> tracked_torque_nm;
  // The validation's search, when a report has it (add_search): its servo-target offsets
  // [frame * nu + actuator], and the support labels and feed-forward it ran with.
  std::vector<double> search_offset_rad;
  motion::ContactLabels search_support;
  std::vector<double> search_torque_nm;
  bool has_search() const { return !search_offset_rad.empty(); }
  int frames() const { return subject.motion.frame_count(); }
  double frame_time_s() const { return subject.motion.frame_time_s; }
  int nq() const { return creature.model->nq; }
  // The frame shown at `seconds` into the clip (clamped).
  int frame_at(double seconds) const;
};

// Builds the figure of a subject (validate::subject_of). Throws motion::Error when the model cannot
// be built for it or does not match its motion.
std::unique_ptr<Figure> make_figure(validate::Subject subject);

// Adds a validation's search (validate::read_search_offsets) to the figure. Throws motion::Error
// naming `origin` when it is not of this clip and model.
void add_search(Figure& figure, std::vector<double> offsets_rad, int frames, int nu, const std::string& origin);

enum class RolloutMode { Plain, Assisted, Search };
const char* rollout_mode_name(RolloutMode mode);  // "plain", "assisted", "search"

// The figure's body simulated tracking its clip, as validate's rollouts do (the same controller,
// feed-forward and labels, so the same states), kept frame by frame so that scrubbing back costs
// nothing. Unlike track() it runs on past a fall, to show it, for two seconds; later frames show
// where it lay then (a long clip's sheet would otherwise simulate a lying body for minutes). Search
// replays the validation's search (the figure must have one).
class Rollout {
 public:
  Rollout(const Figure& figure, RolloutMode mode);
  RolloutMode mode() const { return mode_; }
  // Simulates up to frame f when it has not yet, then puts that frame's state in `d` (a data of the
  // figure's model) with its contacts and forces computed.
  void state_at(int f, mjData* d);
  void simulate_to(int f);
  int simulated_frames() const { return static_cast<int>(points_.size()); }
  static constexpr double kAfterFall_s = 2;
  int fall_frame() const { return fall_; }  // the first frame a termination rule broke; -1: none so far
  const std::string& failure() const { return failure_; }
  const sim::FrameCheck& check(int f) const { return checks_[f]; }  // f < simulated_frames()
  double steps_per_second() const;  // physics speed so far (wall clock)
  // Where sole `foot`'s site was at frame f (f < simulated_frames()): x, y, z in the world.
  const double* sole_position_m(int f, int foot) const { return &sole_m_[(static_cast<size_t>(f) * feet_ + foot) * 3]; }

 private:
  void record();  // the live state as the next frame
  const Figure& figure_;
  RolloutMode mode_;
  sim::TrackingOptions options_;
  sim::Tracker tracker_;
  sim::DataPtr live_;
  std::vector<sim::RolloutPoint> points_;
  std::vector<sim::FrameCheck> checks_;
  int feet_ = 0;
  std::vector<double> sole_m_;  // [(frame * feet + foot) * 3]
  int fall_ = -1;
  std::string failure_;
  double seconds_ = 0;
};

// The whole view: the target figure and, when given, its source.
struct Stage {
  std::unique_ptr<Figure> target, source;
  std::string title;
  double source_offset_m = 0;  // the source stands this far along +Y (beside the target; MuJoCo world)
};

// `target` and `source` (null: none) as subject_of gives them.
Stage make_stage(validate::Subject target, std::unique_ptr<validate::Subject> source, const std::string& title);

}  // namespace puppetry::view
