#include "view/stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "models/mjcf.h"
#include "sim/replay.h"
#include "validate/plausibility.h"

namespace puppetry::view {

int Figure::frame_at(double seconds) const {
  const int f = static_cast<int>(std::floor(seconds / frame_time_s() + 1e-6));
  return std::clamp(f, 0, std::max(0, frames() - 1));
}

std::unique_ptr<Figure> make_figure(validate::Subject subject) {
  auto fig = std::make_unique<Figure>();
  fig->subject = std::move(subject);
  const motion::Motion& m = fig->subject.motion;
  if (m.frame_count() < 1) throw motion::Error(fig->subject.spec.name + ": the clip has no frames");
  models::MjcfOptions options;
  options.self_collision = false;  // as validate builds it: the rollouts are the report's
  options.checker_floor = true;
  fig->creature = sim::Creature::build(fig->subject.spec, options);
  sim::check_model_matches_motion(fig->creature, m, 0);
  fig->labels = motion::label_contacts(m, fig->subject.roles);
  fig->qpos = models::motion_qpos(m, fig->creature.mjcf);
  fig->dynamics = sim::inverse_dynamics(fig->creature, m, fig->labels);
  validate::RolloutReference reference = validate::rollout_reference(fig->creature, m, fig->labels, fig->dynamics);
  fig->tracked = std::move(reference.shift.motion);
  fig->tracked_torque_nm = std::move(reference.id.hinge_torque_nm);
  const mjModel* model = fig->creature.model.get();
  sim::DataPtr d(mj_makeData(model));
  fig->com_m.resize(static_cast<size_t>(m.frame_count()) * 3);
  for (int f = 0; f < m.frame_count(); ++f) {
    std::copy_n(&fig->qpos[static_cast<size_t>(f) * model->nq], model->nq, d->qpos);
    mj_kinematics(model, d.get());
    mj_comPos(model, d.get());
    std::copy_n(d->subtree_com, 3, &fig->com_m[static_cast<size_t>(f) * 3]);  // body 0's subtree: all of it
  }
  return fig;
}

void add_search(Figure& fig, std::vector<double> offsets_rad, int frames, int nu, const std::string& origin) {
  if (frames != fig.frames() || nu != fig.creature.model->nu) {
    throw motion::Error(origin + ": the search's " + std::to_string(frames) + " frames × " + std::to_string(nu) +
                        " actuators are not this clip's " + std::to_string(fig.frames()) + " × " + std::to_string(fig.creature.model->nu));
  }
  // As validate's search ran: it may stand on every sole near the floor, with the inverse dynamics of those.
  fig.search_support = sim::support_labels(fig.labels, sim::kinematic_replay(fig.creature, fig.tracked),
                                           validate::AnalysisOptions{}.support_height_m);
  fig.search_torque_nm = sim::inverse_dynamics(fig.creature, fig.tracked, fig.search_support).hinge_torque_nm;
  fig.search_offset_rad = std::move(offsets_rad);
}

const char* rollout_mode_name(RolloutMode mode) {
  return mode == RolloutMode::Plain ? "plain" : mode == RolloutMode::Assisted ? "assisted" : "search";
}

namespace {
sim::TrackingOptions tracking_options(RolloutMode mode) {
  sim::TrackingOptions o;
  o.assist = mode == RolloutMode::Assisted;
  return o;
}
const Figure& checked(const Figure& fig, RolloutMode mode) {
  if (mode == RolloutMode::Search && !fig.has_search()) throw motion::Error("--rollout search: the report has no search (validate --search)");
  return fig;
}
}  // namespace

Rollout::Rollout(const Figure& figure, RolloutMode mode)
    : figure_(figure),
      mode_(mode),
      options_(tracking_options(mode)),
      tracker_(checked(figure, mode).creature, figure.tracked, options_,
               mode == RolloutMode::Search ? &figure.search_torque_nm : &figure.tracked_torque_nm,
               mode == RolloutMode::Search ? &figure.search_support : &figure.labels),
      live_(tracker_.start()) {
  feet_ = static_cast<int>(figure.creature.sole_site.size());
  record();
}

void Rollout::record() {
  const int g = simulated_frames();
  points_.push_back(tracker_.save(live_.get()));
  checks_.push_back(tracker_.check(live_.get(), g));
  if (fall_ < 0 && !checks_.back().failure.empty()) fall_ = g, failure_ = checks_.back().failure;
  for (int site : figure_.creature.sole_site) sole_m_.insert(sole_m_.end(), live_->site_xpos + 3 * site, live_->site_xpos + 3 * site + 3);
}

void Rollout::simulate_to(int f) {
  f = std::min(f, figure_.frames() - 1);
  if (fall_ >= 0) f = std::min(f, fall_ + static_cast<int>(std::lround(kAfterFall_s / figure_.frame_time_s())));
  const auto start = std::chrono::steady_clock::now();
  while (simulated_frames() <= f) {
    const int f = simulated_frames() - 1;
    // The search's offsets for the step f → f + 1 are stored at frame f + 1.
    const int nu = figure_.creature.model->nu;
    tracker_.advance(live_.get(), f, mode_ == RolloutMode::Search ? &figure_.search_offset_rad[static_cast<size_t>(f + 1) * nu] : nullptr);
    record();
  }
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Rollout::state_at(int f, mjData* d) {
  f = std::clamp(f, 0, figure_.frames() - 1);
  simulate_to(f);
  tracker_.resume(points_[std::min(f, simulated_frames() - 1)], d);
  mj_forward(figure_.creature.model.get(), d);  // contacts and their forces at this state, for the overlays
}

double Rollout::steps_per_second() const {
  return seconds_ > 0 ? (simulated_frames() - 1) * tracker_.substeps() / seconds_ : 0;
}

Stage make_stage(validate::Subject target, std::unique_ptr<validate::Subject> source, const std::string& title) {
  Stage s;
  s.title = title;
  s.target = make_figure(std::move(target));
  if (source) {
    s.source = make_figure(std::move(*source));
    // Side by side with a body's width between them, whatever their sizes.
    s.source_offset_m = 1.5 * (s.target->subject.leg_m + s.source->subject.leg_m);
  }
  return s;
}

}  // namespace puppetry::view
