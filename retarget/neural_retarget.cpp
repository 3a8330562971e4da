#include "retarget/neural_retarget.h"

#include <cmath>
#include <filesystem>

#include "metrics/gait_timing.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "retarget/evaluate.h"
#include "retarget/features.h"
#include "transfer/analysis.h"
#include "transfer/correspondence.h"
#include "transfer/foot_lock.h"

namespace puppetry::retarget {

namespace {

constexpr double kG = 9.81;

// The kinematic method's carry of `source` onto `to` at equal Froude number, at `fps` (0: the
// source's), the rest of `o` as given: how a source reaches the networks and what their feet follow.
motion::Motion kinematic_carry(const motion::Motion& source, const transfer::Body& sb, const transfer::Body& to, double fps,
                               transfer::RetargetOptions o) {
  o.method = "kinematic", o.froude_time = true, o.fps = fps;
  return transfer::retarget_kinematic(source, sb, to, transfer::correspond(sb, to), o).motion;
}

// `motion` on the autoencoder's own skeleton: as it is when it fits and stands as tall, else through
// the kinematic method (lengths by the leg ratio, time by equal Froude number).
motion::Motion onto_species(const motion::Motion& source, const transfer::Body& sb, const AeModel& ae, const transfer::Body& species,
                            const transfer::RetargetOptions& o) {
  bool fits = std::abs(sb.leg_length_m / species.leg_length_m - 1) < 0.01;
  try {
    check_fits(ae, source, "source");
  } catch (const motion::Error&) {
    fits = false;
  }
  return fits ? source : kinematic_carry(source, sb, species, 0, o);
}

}  // namespace

motion::Motion paced_species_clip(const motion::Motion& source, const transfer::Body& sb, const AeModel& source_ae,
                                  const transfer::Body& species, const transfer::Body& target, const transfer::RetargetOptions& o) {
  // Paced as the pairs were: the species' clip played at the target's pace, at the models' rate.
  motion::Motion paced = onto_species(source, sb, source_ae, species, o);
  paced.frame_time_s *= std::sqrt(target.leg_length_m / species.leg_length_m);
  return motion::resample(paced, source_ae.spec.fps);
}

PairedClip real_pair(const std::string& name, const motion::Motion& source, const transfer::Body& sb, const AeModel& source_ae,
                     const std::string& source_creature, const std::string& target_creature) {
  const transfer::Body species = transfer::load_body(source_creature), tb = transfer::load_body(target_creature);
  PairedClip pair;
  pair.name = name;
  pair.real = true;
  pair.source = paced_species_clip(source, sb, source_ae, species, tb, {});
  pair.target = kinematic_carry(source, sb, tb, source_ae.spec.fps, {});
  const int frames = std::min(pair.source.frame_count(), pair.target.frame_count());
  pair.source = motion::crop(pair.source, 0, frames), pair.target = motion::crop(pair.target, 0, frames);
  return pair;
}

std::string transfer_model_path(const std::string& dir, const std::string& method, const std::string& from, const std::string& to) {
  return (std::filesystem::path(dir) / method / (from + "-" + to + ".map")).string();
}

NeuralModels load_neural_models(const std::string& dir, const std::string& method, const std::string& from, const std::string& to) {
  if (!std::filesystem::is_directory(dir)) throw motion::Error("--models " + dir + ": not a folder (train-transfer writes one)");
  NeuralModels m;
  m.method = method;
  const std::string map = transfer_model_path(dir, method, from, to);
  if (!std::filesystem::exists(map))
    throw motion::Error(map + ": no " + method + " model from " + from + " to " + to + " (train it with puppetry train-transfer)");
  m.map = load_transfer_model(map);
  // A shared latent space keeps its own autoencoders beside its record.
  const std::filesystem::path ae_dir = m.map.spec.shared ? std::filesystem::path(map).parent_path() : std::filesystem::path(dir);
  m.source = load_model((ae_dir / (from + ".pmodel")).string());
  m.target = load_model((ae_dir / (to + ".pmodel")).string());
  check_transfer_fits(m.map, m.source, m.target, map);
  if (m.map.spec.method != method) throw motion::Error(map + ": a " + m.map.spec.method + " model, not " + method);
  return m;
}

transfer::RetargetResult retarget_neural(const motion::Motion& source, const transfer::Body& sb, const NeuralModels& models,
                                         const transfer::RetargetOptions& o) {
  if (!o.froude_time) throw motion::Error("--time keep: the neural methods pace by equal Froude number, as their training pairs were made");
  const TransferSpec& spec = models.map.spec;
  const transfer::Body species = transfer::load_body(spec.source_creature), tb = transfer::load_body(spec.target_creature);
  transfer::RetargetResult result;
  transfer::RetargetSummary& sum = result.summary;
  sum.method = models.method;
  sum.length_scale = tb.leg_length_m / sb.leg_length_m;
  sum.time_scale = std::sqrt(sum.length_scale);
  sum.source_froude = std::pow(metrics::path_speed_m_s(source), 2) / (kG * sb.leg_length_m);

  const motion::Motion paced = paced_species_clip(source, sb, models.source, species, tb, o);
  const ClipFeatures clip = clip_features(with_dummies(models.source, paced), models.source.joints, models.source.spec.heading);
  const torch::Tensor condition = frame_condition(paced, species.roles, species.leg_length_m);
  const ClipFeatures rest = clip_features(motion::rest_motion(models.target.spec.skeleton, 2, paced.frame_time_s), models.target.joints,
                                          models.target.spec.heading);
  const int channels = static_cast<int>(clip.features.size(0)), n = spec.frames_per_latent;
  const AeModel &from = models.source, &to = models.target;
  // The skeletal convolutions cache their packed weights: one clip at a time through the networks.
  std::unique_lock<std::mutex> lock(*models.network_mutex);
  const torch::Tensor decoded = overlap_add(torch::cat({clip.features, condition}, 0), to.spec.window_frames, n,
      [&](const torch::Tensor& windows, const std::vector<int64_t>&) {
        const torch::Tensor latent = from.net->encode(from.net->primal_of(from.net->normalise(windows.narrow(1, 0, channels))));
        std::vector<torch::Tensor> conditions;
        for (int64_t i = 0; i < windows.size(0); ++i) conditions.push_back(latent_condition(windows[i].narrow(0, channels, 4), n));
        const torch::Tensor mapped = spec.shared ? latent : models.map.net->forward(latent, torch::stack(conditions));
        const torch::Tensor bones = to.net->normalise_offsets(rest.offsets.unsqueeze(0)).expand({windows.size(0), -1});
        return to.net->denormalise(to.net->decode(mapped, bones));
      });
  lock.unlock();
  motion::Motion out = without_dummies(to, motion_from_features(to.spec.skeleton, to.joints, decoded, motion::Vec3::Zero(), 0, paced.frame_time_s));
  const double source_facing_rad = transfer::heading_yaw_rad(paced, species.roles, motion::forward_kinematics(paced)).front();
  if (o.neural_root == "source") {
    // The root travels as the source does, scaled by dynamic similarity (lengths by the leg ratio,
    // the time already paced): the network's own travel slows a sprint and drifts a standing clip.
    // Each species reads its heading off its own root axis: the step turns from one frame to the other.
    const double target_offset = transfer::heading_yaw_rad(out, tb.roles, motion::forward_kinematics(out)).front();
    const motion::Quat between = transfer::yaw_quat(target_offset - (source_facing_rad - clip.start_yaw_rad));
    const int64_t g = static_cast<int64_t>(to.joints.size()) * kDualQuatChannels, sg = static_cast<int64_t>(from.joints.size()) * kDualQuatChannels;
    const double scale = tb.leg_length_m / species.leg_length_m;
    torch::Tensor features = decoded.clone();
    auto src = clip.features.accessor<float, 2>();
    auto dst = features.accessor<float, 2>();
    for (int64_t f = 0; f < features.size(1); ++f) {
      const motion::Vec3 step = scale * motion::rotate(between, motion::Vec3(src[sg][f], 0, src[sg + 2][f]));
      dst[g][f] = static_cast<float>(step.x()), dst[g + 2][f] = static_cast<float>(step.z()), dst[g + 3][f] = src[sg + 3][f];
    }
    out = without_dummies(to, motion_from_features(to.spec.skeleton, to.joints, features, motion::Vec3::Zero(), 0, paced.frame_time_s));
  }
  // Rigs read their heading off different root axes: the output is turned to face where the
  // source faces at its first frame (read off both bodies' sides), and starts where it starts.
  const double turn = source_facing_rad - transfer::heading_yaw_rad(out, tb.roles, motion::forward_kinematics(out)).front();
  out = motion::rotate_about_up(out, turn);
  const motion::Vec3 start = paced.translation(0, 0) * sum.length_scale;
  out = motion::translate(out, motion::Vec3(start.x() - out.translation(0, 0).x(), 0, start.z() - out.translation(0, 0).z()));
  out = motion::resample(out, o.fps > 0 ? o.fps : source.fps());

  // Part 1's foot locking. With `contacts = "source"` the feet step where and when the kinematic
  // method puts them (the source's footfalls, scaled; contact timing follows the source's phase)
  // and the root travels its path; with "own" each stance the network decodes is held where it
  // touches down. Either way the legs are then solved, and locked again on the output's own stances.
  const double fps = out.fps();
  const int release = std::max(1, static_cast<int>(std::lround(0.12 * fps)));
  transfer::FootGoals goals;
  if (o.contacts == "source") {
    const motion::Motion steps = kinematic_carry(source, sb, tb, fps, o);
    const int F = std::min(out.frame_count(), steps.frame_count());
    out = motion::crop(out, 0, F);
    if (o.neural_root == "source")
      for (int f = 0; f < F; ++f) out.translation(f, 0).x() = steps.translation(f, 0).x(), out.translation(f, 0).z() = steps.translation(f, 0).z();
    goals = transfer::own_contact_goals(motion::crop(steps, 0, F), tb);
  } else {
    goals = transfer::own_contact_goals(out, tb);
  }
  transfer::lock_stances(goals, release);
  transfer::lower_to_reach(out, goals, std::max(1, static_cast<int>(std::lround(0.1 * fps))));
  transfer::ReachOptions reach;
  reach.iterations = o.ik_iterations, reach.threads = o.threads, reach.ranges = tb.joint_ranges;
  transfer::reach_goals(out, goals, reach);
  goals = transfer::own_contact_goals(out, tb);
  transfer::lock_stances(goals, release);
  const motion::IkSummary ik = transfer::reach_goals(out, goals, reach);
  transfer::hold_stance_orientations(out, tb, goals, release);
  sum.ik_mean_miss_m = ik.mean_miss_m, sum.ik_max_miss_m = ik.max_miss_m;
  const motion::ContactLabels labels = motion::label_contacts(out, tb.roles);
  for (size_t i = 0; i < labels.feet.size(); ++i) {
    transfer::FootReport f;
    f.target = out.skeleton.joints[labels.feet[i]].name;
    f.driver = "network";
    f.stances = labels.stance_count(static_cast<int>(i));
    f.duty_factor = labels.duty_factor(static_cast<int>(i));
    sum.feet.push_back(f);
  }
  sum.frames = out.frame_count(), sum.fps = fps, sum.seconds = out.frame_count() * out.frame_time_s;
  result.motion = std::move(out);
  return result;
}

}  // namespace puppetry::retarget
