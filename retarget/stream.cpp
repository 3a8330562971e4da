#include "retarget/stream.h"

#include <cmath>

#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "retarget/features.h"
#include "transfer/analysis.h"
#include "transfer/foot_lock.h"

namespace puppetry::retarget {

namespace {

motion::Motion concatenated(const std::deque<motion::Motion>& frames) {
  motion::Motion m = frames.front();
  for (size_t i = 1; i < frames.size(); ++i) {
    m.rotations.insert(m.rotations.end(), frames[i].rotations.begin(), frames[i].rotations.end());
    m.translations.insert(m.translations.end(), frames[i].translations.begin(), frames[i].translations.end());
  }
  return m;
}

// The pose a fraction `u` of the way from `a` to `b` (1-frame motions).
motion::Motion between(const motion::Motion& a, const motion::Motion& b, double u) {
  motion::Motion m = a;
  for (size_t j = 0; j < m.rotations.size(); ++j) {
    m.rotations[j] = motion::slerp(a.rotations[j], b.rotations[j], u);
    m.translations[j] = (1 - u) * a.translations[j] + u * b.translations[j];
  }
  return m;
}

}  // namespace

StreamRetargeter::StreamRetargeter(const NeuralModels& models, const motion::Skeleton& source_skeleton, double source_frame_time_s,
                                   const transfer::RetargetOptions& options)
    : models_(models), options_(options) {
  check_fits(models.source, motion::rest_motion(source_skeleton, 1, source_frame_time_s),
             "stream (streaming takes the species' own skeleton: retarget a clip onto it first)");
  if (!(source_frame_time_s > 0)) throw motion::Error("stream: the frame time must be positive");
  species_ = transfer::load_body(models.map.spec.source_creature);
  target_ = transfer::load_body(models.map.spec.target_creature);
  source_dt_ = source_frame_time_s;
  pace_ = std::sqrt(target_.leg_length_m / species_.leg_length_m);
  scale_ = target_.leg_length_m / species_.leg_length_m;
  window_ = models.target.spec.window_frames, hop_ = models.map.spec.frames_per_latent, lookahead_ = hop_;
  down_since_.assign(target_.roles.feet().size(), -1);
  held_.assign(target_.roles.feet().size(), motion::Vec3::Zero());
  const AeModel& to = models.target;
  torch::InferenceMode inference;
  target_bones_ = to.net->normalise_offsets(
      clip_features(motion::rest_motion(to.spec.skeleton, 2, frame_time_s()), to.joints, to.spec.heading).offsets.unsqueeze(0));
}

std::vector<motion::Motion> StreamRetargeter::push(const motion::Motion& frame) {
  if (frame.frame_count() != 1 || frame.joint_count() + static_cast<int>(models_.source.spec.dummies.size()) != models_.source.spec.skeleton.joint_count())
    throw motion::Error("stream: a frame of another skeleton");
  std::vector<motion::Motion> out;
  const double dt = 1.0 / models_.source.spec.fps;
  const double now_s = inputs_ * source_dt_;
  if (inputs_ == 0) {
    // The window starts full of the first frame, so output begins after a hop and the lookahead.
    for (int i = 0; i < window_ - hop_ - lookahead_; ++i) buffer_.push_back(frame);
    previous_input_ = frame;
  }
  // Paced frames due by now: paced frame k shows the source at k·dt / pace seconds.
  for (; paced_ * dt / pace_ <= now_s + 1e-9; ++paced_) {
    const double t = paced_ * dt / pace_;
    const double u = inputs_ == 0 ? 1.0 : std::clamp(1 - (now_s - t) / source_dt_, 0.0, 1.0);
    add_paced(between(previous_input_, frame, u), out);
  }
  previous_input_ = frame;
  ++inputs_;
  return out;
}

std::vector<motion::Motion> StreamRetargeter::flush() {
  std::vector<motion::Motion> out;
  if (inputs_ == 0) return out;
  const long long due = paced_, before = emitted_;
  for (; emitted_ < due; ++paced_) add_paced(previous_input_, out);
  out.resize(static_cast<size_t>(due - before));
  emitted_ = due;
  return out;
}

void StreamRetargeter::add_paced(motion::Motion frame, std::vector<motion::Motion>& out) {
  frame.frame_time_s = 1.0 / models_.source.spec.fps;
  buffer_.push_back(std::move(frame));
  if (static_cast<int>(buffer_.size()) > window_) buffer_.pop_front();
  if (static_cast<int>(buffer_.size()) == window_ && (paced_ + 1) % hop_ == 0) {
    const size_t before = out.size();
    run_window(out);
    emitted_ += static_cast<long long>(out.size() - before);
  }
}

void StreamRetargeter::run_window(std::vector<motion::Motion>& out) {
  const AeModel &from = models_.source, &to = models_.target;
  const motion::Motion clip = concatenated(buffer_);
  const ClipFeatures f = clip_features(with_dummies(from, clip), from.joints, from.spec.heading);
  const torch::Tensor condition = latent_condition(frame_condition(clip, species_.roles, species_.leg_length_m), hop_);
  torch::Tensor decoded;
  {
    torch::InferenceMode inference;
    const std::lock_guard<std::mutex> lock(*models_.network_mutex);
    const torch::Tensor latent = from.net->encode(from.net->primal_of(from.net->normalise(f.features.unsqueeze(0))));
    const torch::Tensor mapped = models_.map.spec.shared ? latent : models_.map.net->forward(latent, condition.unsqueeze(0));
    decoded = to.net->denormalise(to.net->decode(mapped, target_bones_))[0];
  }
  // The root travels as the source does, scaled; each species reads its heading off its own axis.
  const int64_t g = static_cast<int64_t>(to.joints.size()) * kDualQuatChannels, sg = static_cast<int64_t>(from.joints.size()) * kDualQuatChannels;
  const int64_t first = window_ - hop_ - lookahead_;
  if (!started_) {
    const motion::Motion probe = without_dummies(to, motion_from_features(to.spec.skeleton, to.joints, decoded, motion::Vec3::Zero(), 0, clip.frame_time_s));
    const double source_facing = transfer::heading_yaw_rad(clip, species_.roles, motion::forward_kinematics(clip)).front();
    const double target_offset = transfer::heading_yaw_rad(probe, target_.roles, motion::forward_kinematics(probe)).front();
    offset_rad_ = target_offset - (source_facing - f.start_yaw_rad);
    yaw_rad_ = source_facing - target_offset;  // decoded from yaw 0 it would face target_offset
    const motion::Vec3 start = clip.translation(static_cast<int>(first), 0) * scale_;
    at_ = {start.x(), 0, start.z()};
  }
  const motion::Quat turn = transfer::yaw_quat(offset_rad_);
  auto src = f.features.accessor<float, 2>();
  torch::Tensor region = decoded.narrow(1, first, hop_).clone();
  auto dst = region.accessor<float, 2>();
  for (int64_t i = 0; i < hop_; ++i) {
    const motion::Vec3 step = scale_ * motion::rotate(turn, motion::Vec3(src[sg][first + i], 0, src[sg + 2][first + i]));
    dst[g][i] = static_cast<float>(step.x()), dst[g + 2][i] = static_cast<float>(step.z()), dst[g + 3][i] = src[sg + 3][first + i];
  }
  if (started_) {
    // Cross-faded from the previous window's decode of the same frames (its travel kept: it is the source's).
    const torch::Tensor ramp = (torch::arange(1, hop_ + 1, torch::kFloat) / (hop_ + 1)).unsqueeze(0);
    torch::Tensor blended = settled_ * (1 - ramp) + region * ramp;
    blended.narrow(0, g, 4).copy_(region.narrow(0, g, 4));
    region = blended;
  }
  settled_ = decoded.narrow(1, first + hop_, hop_).clone();
  started_ = true;
  for (int64_t i = 0; i < hop_; ++i) out.push_back(emit(region.narrow(1, i, 1)));
}

motion::Motion StreamRetargeter::emit(const torch::Tensor& column) {
  const AeModel& to = models_.target;
  motion::Motion m = without_dummies(to, motion_from_features(to.spec.skeleton, to.joints, column, at_, yaw_rad_, frame_time_s()));
  auto c = column.accessor<float, 2>();
  const int64_t g = static_cast<int64_t>(to.joints.size()) * kDualQuatChannels;
  at_ += motion::rotate(transfer::yaw_quat(yaw_rad_), motion::Vec3(c[g][0], 0, c[g + 2][0]));
  yaw_rad_ += c[g + 3][0];
  // Feet: labelled over the last second of output; held from touchdown while down, eased after.
  recent_.push_back(m);
  if (recent_.size() > static_cast<size_t>(std::lround(1 / frame_time_s()))) recent_.pop_front();
  const motion::ContactLabels labels = motion::label_contacts(concatenated(recent_), target_.roles);
  transfer::FootGoals goals = transfer::own_contact_goals(m, target_);
  const motion::Poses poses = motion::forward_kinematics(m);
  const int release = std::max(1, static_cast<int>(std::lround(0.12 / frame_time_s())));
  for (size_t i = 0; i < goals.feet.size(); ++i) {
    const bool down = labels.in_contact(static_cast<int>(i), labels.frames - 1);
    motion::Vec3 own = poses.position(0, goals.soles[i]);
    if (down) {
      if (down_since_[i] < 0) held_[i] = {own.x(), goals.ground_height_m[i], own.z()};
      down_since_[i] = 0;
      goals.goal_m[i] = held_[i];
    } else if (down_since_[i] >= 0 && down_since_[i] < release) {
      const double u = (++down_since_[i]) / (release + 1.0), s = u * u * (3 - 2 * u);
      goals.goal_m[i] = (1 - s) * held_[i] + s * own;
    } else {
      down_since_[i] = -1;
    }
    goals.contact[i] = down;
  }
  transfer::ReachOptions reach;
  reach.iterations = options_.ik_iterations, reach.threads = 1, reach.ranges = target_.joint_ranges;
  transfer::reach_goals(m, goals, reach);
  return m;
}

}  // namespace puppetry::retarget
