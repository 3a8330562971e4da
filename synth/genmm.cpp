#include "synth/genmm.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/quat.h"
#include "motion/roles.h"
#include "synth/patches.h"

namespace puppetry::synth {

bool SynthesisOptions::Validate(std::string* why) const {
  auto bad = [why](const std::string& w) { return (why ? *why = w : w), false; };
  if (!(seconds > 0) || seconds > 3600) return bad("--seconds: more than 0 and at most 3600");
  if (patch_frames < 3 || patch_frames > 101 || patch_frames % 2 == 0) return bad("--patch: an odd number of frames from 3 to 101");
  if (!(pyramid_factor > 0.3) || pyramid_factor >= 1) return bad("pyramid factor: above 0.3 and below 1");
  if (!(coarse_ratio > 0) || coarse_ratio > 1) return bad("coarse ratio: above 0 and at most 1");
  if (iterations < 1 || iterations > 50) return bad("iterations: from 1 to 50");
  if (!(alpha > 0)) return bad("alpha: above 0");
  if (pca_dims < 0) return bad("PCA dimensions: 0 (none) or more");
  if (!(fps >= 0) || fps > 1000) return bad("--fps: from 0 (the exemplars' own) to 1000");
  if (!(seam_blend_s > 0) || seam_blend_s > 1) return bad("seam blend: above 0 and at most 1 s");
  if (!(seam_cost >= 0)) return bad("--seam-cost: 0 or more");
  return true;
}

namespace {

// Channels: the root's world velocity x, z (meters a frame) and height, then each joint's local
// rotation in 6D (the root's is its world rotation), as GenMM represents motion.
constexpr int kRootChannels = 3;

// The root's heading: its world rotation's twist about the up axis, unwrapped over the clip.
std::vector<double> heading_yaw_rad(const motion::Motion& m) {
  std::vector<double> yaw(m.frame_count());
  for (int f = 0; f < m.frame_count(); ++f) {
    const motion::Quat& q = m.rotation(f, 0);
    yaw[f] = 2 * std::atan2(q.y, q.w);
    if (f > 0) yaw[f] -= 2 * motion::kPi * std::round((yaw[f] - yaw[f - 1]) / (2 * motion::kPi));
  }
  return yaw;
}

// Each element the mean of those within `half` of it (a std::vector or an Eigen vector).
template <typename Vector>
Vector moving_mean(const Vector& v, int half) {
  using T = typename Vector::value_type;
  const int F = static_cast<int>(v.size());
  std::vector<T> sums(F + 1, T(0));
  for (int f = 0; f < F; ++f) sums[f + 1] = sums[f] + v[f];
  Vector out = v;
  for (int f = 0; f < F; ++f) {
    const int a = std::max(0, f - half), b = std::min(F, f + half + 1);
    out[f] = (sums[b] - sums[a]) / static_cast<T>(b - a);
  }
  return out;
}

// The heading copied runs are laid by: the root's twist averaged over a second (a stride), so
// that a seam between two phases of a stride's sway does not turn the rest of the output by it.
std::vector<double> travel_heading_yaw_rad(const motion::Motion& m) {
  return moving_mean(heading_yaw_rad(m), std::max(1, static_cast<int>(std::lround(0.5 * m.fps()))));
}

motion::Quat yaw_turn(double yaw_rad) { return {std::cos(yaw_rad / 2), 0, std::sin(yaw_rad / 2), 0}; }

// With `heading_local` (guided synthesis, copied runs), the root's velocity is in its heading
// frame, its rotation is relative to its heading, and a last channel holds the heading's turn a
// frame: a source may walk where no exemplar walks. Velocities are central differences; with
// `for_runs` each frame's step to the next (the last frame's: the one before), which sum back to
// the exemplar's own path exactly, in its travel heading.
Features features_of(const motion::Motion& m, bool heading_local = false, bool for_runs = false) {
  const int F = m.frame_count(), J = m.joint_count();
  Features x(F, kRootChannels + 6 * J + (heading_local ? 1 : 0));
  const std::vector<double> yaw = !heading_local ? std::vector<double>(F, 0.0) : for_runs ? travel_heading_yaw_rad(m) : heading_yaw_rad(m);
  for (int f = 0; f < F; ++f) {
    const motion::Vec3& p = m.root_position(f);
    const int after = for_runs ? std::max(1, std::min(f + 1, F - 1)) : std::min(f + 1, F - 1);
    const int before = for_runs ? after - 1 : std::max(f - 1, 0);
    const double span = std::max(1, after - before);
    const motion::Quat unturn = yaw_turn(-yaw[for_runs ? before : f]);
    const motion::Vec3 v = motion::rotate(unturn, (m.root_position(after) - m.root_position(before)) / span);
    x(f, 0) = static_cast<float>(v.x());
    x(f, 1) = static_cast<float>(p.y());
    x(f, 2) = static_cast<float>(v.z());
    for (int j = 0; j < J; ++j) {
      const std::array<double, 6> r = motion::to_6d(j == 0 ? motion::mul(yaw_turn(-yaw[f]), m.rotation(f, 0)) : m.rotation(f, j));
      for (int k = 0; k < 6; ++k) x(f, kRootChannels + 6 * j + k) = static_cast<float>(r[k]);
    }
    if (heading_local) x(f, kRootChannels + 6 * J) = static_cast<float>((yaw[after] - yaw[before]) / span);
  }
  return x;
}

// Why `a` is not `first` (the first exemplar's skeleton): "" when the joints and parents agree.
std::string skeleton_difference(const motion::Skeleton& a, const motion::Skeleton& first) {
  if (a.joint_count() != first.joint_count())
    return std::to_string(a.joint_count()) + " joints, the first exemplar has " + std::to_string(first.joint_count());
  for (int j = 0; j < first.joint_count(); ++j) {
    if (a.joints[j].name != first.joints[j].name || a.joints[j].parent != first.joints[j].parent)
      return "joint " + std::to_string(j) + " is " + a.joints[j].name + ", the first exemplar's is " + first.joints[j].name;
  }
  return "";
}

void check_exemplars(const std::vector<motion::Motion>& ex, int p) {
  if (ex.empty()) throw motion::Error("synthesize: give at least one exemplar");
  const motion::Skeleton& s = ex[0].skeleton;
  for (size_t i = 0; i < ex.size(); ++i) {
    const std::string name = "exemplar " + std::to_string(i + 1);
    if (ex[i].frame_count() < 2 * p) {
      throw motion::Error(name + ": " + std::to_string(ex[i].frame_count()) + " frames, shorter than two patches (" +
                          std::to_string(2 * p) + ")");
    }
    const std::string differs = skeleton_difference(ex[i].skeleton, s);
    if (!differs.empty()) throw motion::Error(name + ": another skeleton (" + differs + ")");
    if (std::abs(ex[i].frame_time_s - ex[0].frame_time_s) > 1e-6) {
      throw motion::Error(name + ": another frame rate (" + std::to_string(ex[i].fps()) + " fps; resample it to " + std::to_string(ex[0].fps()) + ")");
    }
  }
}

// Each of `columns` of `x` replaced by its mean over the frames within `half` of each frame.
void smooth_columns(Features& x, const std::vector<int>& columns, int half) {
  for (int c : columns) x.col(c) = moving_mean(Eigen::VectorXf(x.col(c)), half);
}

// `guide` at `fps`, run on a moment past its end (its last pose, its root at its last velocity)
// so that it spans its whole length at that rate (resample() stops at the last whole frame).
motion::Motion guide_at(const motion::Motion& guide, double fps) {
  motion::Motion padded = guide;
  const int J = guide.joint_count(), last = guide.frame_count() - 1;
  const motion::Vec3 step = last > 0 ? motion::Vec3(guide.root_position(last) - guide.root_position(last - 1)) : motion::Vec3::Zero();
  for (int k = 1, extra = static_cast<int>(std::ceil(guide.fps() / fps)); k <= extra; ++k) {
    for (int j = 0; j < J; ++j) padded.rotations.push_back(guide.rotation(last, j));
    padded.translations.push_back(guide.translation(last, 0) + k * step);
    for (int j = 1; j < J; ++j) padded.translations.push_back(guide.translation(last, j));
  }
  return motion::resample(padded, fps);
}

// The guide (guided synthesis) and what of it every match holds to.
struct Guide {
  const motion::Motion* motion = nullptr;
  GuideOptions options;
};

Synthesis run_synthesis(const std::vector<motion::Motion>& input, const SynthesisOptions& o, const Guide& guide) {
  std::string why;
  if (!o.Validate(&why)) throw motion::Error(why);
  const bool guided = guide.motion != nullptr;
  const int p = o.patch_frames;
  if (input.empty()) throw motion::Error("synthesize: give at least one exemplar");
  check_exemplars(input, 2);  // one skeleton, one rate; their length is checked at the matching rate
  // Without a reference pose keyed before the take (CMU's T-pose frame): copied, it flashes by
  // wherever a run starts at the clip's start, and its patches drew GenMM's matches onto one key.
  std::vector<motion::Motion> given;
  std::vector<int> lead;
  for (const motion::Motion& m : input) {
    lead.push_back(motion::leading_jump_frames(m));
    given.push_back(lead.back() > 0 ? motion::crop(m, lead.back(), m.frame_count()) : m);
  }
  const double rate = given[0].fps();
  const bool resampled = o.fps > 0 && rate > 1.25 * o.fps;
  std::vector<motion::Motion> resampled_exemplars;
  if (resampled) {
    for (const motion::Motion& m : given) resampled_exemplars.push_back(motion::resample(m, o.fps));
  }
  const std::vector<motion::Motion>& exemplars = resampled ? resampled_exemplars : given;
  check_exemplars(exemplars, p);
  const auto start = std::chrono::steady_clock::now();
  const motion::Motion& first = exemplars[0];
  // At the matching rate, a frame more than the length, so that the output at the exemplars' rate
  // can be cut to exactly the frames asked for.
  const double seconds = guided ? guide.motion->duration_s() : o.seconds;
  const motion::Motion guide_motion = guided ? guide_at(*guide.motion, first.fps()) : motion::Motion();
  // Guided: enough frames at the exemplars' rate to span the guide (its last frame's time or just past it).
  const int wanted = guided ? static_cast<int>(std::ceil((guide.motion->frame_count() - 1) * guide.motion->frame_time_s * rate - 1e-9)) + 1
                            : std::max(2, static_cast<int>(std::lround(seconds * rate)));
  const int frames = guided ? guide_motion.frame_count()
                   : resampled && o.loop ? std::max(2 * p, static_cast<int>(std::lround(seconds / first.frame_time_s)))  // the period
                   : resampled ? std::max(2 * p, static_cast<int>(std::ceil(seconds / first.frame_time_s)) + 1) : std::max(2 * p, wanted);
  if (frames < 2 * p) throw motion::Error("synthesize: the guide is " + std::to_string(frames) + " frames at the matching rate, shorter than two patches");
  const int threads = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());

  // Features, the root's channels scaled to weigh like a joint's rotation.
  std::vector<Features> ex;
  int shortest = 1 << 30, total = 0;
  const motion::Roles roles = motion::detect_roles(exemplars[0]);
  const std::vector<int> feet = roles.feet();
  auto with_contacts = [&](const motion::Motion& m, bool heading_local, bool for_runs) {
    Features x = features_of(m, heading_local, for_runs);
    const motion::ContactLabels labels = motion::label_contacts(m, roles);
    x.conservativeResize(Eigen::NoChange, x.cols() + static_cast<Eigen::Index>(feet.size()));
    for (size_t k = 0; k < feet.size(); ++k)
      for (int f = 0; f < m.frame_count(); ++f) x(f, x.cols() - feet.size() + k) = labels.in_contact(static_cast<int>(k), f);
    return x;
  };
  for (const motion::Motion& m : exemplars) {
    ex.push_back(with_contacts(m, guided, false));
    shortest = std::min(shortest, m.frame_count()), total += m.frame_count();
  }
  const int C = static_cast<int>(ex[0].cols());
  const int J = first.joint_count(), rotation_end = kRootChannels + 6 * J;  // then the heading's turn (guided), the contacts
  const int yaw_channel = guided ? rotation_end : -1, contact_begin = rotation_end + (guided ? 1 : 0);
  // Guided: the channels held to the guide in every match: the root's path (speed, turn, height),
  // then the feet's contacts, so that the exemplars' steps fall in step with the guide's.
  std::vector<int> held;
  if (guided) {
    held = guide.options.hold_height ? std::vector<int>{0, 1, 2, yaw_channel} : std::vector<int>{0, 2, yaw_channel};
    if (guide.options.hold_contacts)
      for (int c = contact_begin; c < C; ++c) held.push_back(c);
  }
  const size_t path_channels = guide.options.hold_height ? 4 : 3;  // held's first: what the first match goes by
  Features guide_x = guided ? with_contacts(guide_motion, guided, false) : Features();
  if (guided) {
    // The path's speed and turn as a stride sees them (a mean over half a second): a walk's speed
    // swings within each stride, and a patch matched on that swing is as likely a shuffle's.
    const int half = std::max(1, static_cast<int>(std::lround(0.25 * first.fps())));
    for (Features* x : {&guide_x}) smooth_columns(*x, {0, 2, yaw_channel}, half);
    for (Features& e : ex) smooth_columns(e, {0, 2, yaw_channel}, half);
  }
  Eigen::RowVectorXf mean = Eigen::RowVectorXf::Zero(C), scale = Eigen::RowVectorXf::Ones(C);
  {
    // Guided, the guide counts too: a turning guide among straight exemplars would otherwise have
    // its turn measured against their near-zero spread and outweigh everything else.
    Features all(total + guide_x.rows(), C);
    int r = 0;
    for (const Features& e : ex) all.middleRows(r, e.rows()) = e, r += static_cast<int>(e.rows());
    if (guided) all.middleRows(r, guide_x.rows()) = guide_x;
    const Eigen::RowVectorXf m = all.colwise().mean();
    const Eigen::RowVectorXf sd = ((all.rowwise() - m).array().square().colwise().mean()).sqrt();
    const float rotation_sd = J > 0 ? sd.segment(kRootChannels, 6 * J).mean() : 1.0f;
    for (int c = 0; c < C; ++c) {
      if (c >= kRootChannels && c < rotation_end) continue;  // the rotations as they are
      mean[c] = m[c];
      scale[c] = sd[c] > 1e-6f ? rotation_sd / sd[c] : 0.0f;
    }
    // The path's channels weigh as much as the whole pose's 6·J (√ of their ratio), the
    // contacts as a joint: lighter, and the blur of voted patches drifts to standing still.
    const double weight = guide.options.weight;
    const float path = static_cast<float>(weight * std::sqrt(6.0 * J / static_cast<double>(path_channels)));
    for (size_t k = 0; k < held.size(); ++k) scale[held[k]] *= k < path_channels ? path : static_cast<float>(weight);
    for (Features& e : ex) e = (e.rowwise() - mean).array().rowwise() * scale.array();
    if (guided) guide_x = (guide_x.rowwise() - mean).array().rowwise() * scale.array();
  }

  // The pyramid: from the coarsest level, whose shortest exemplar is coarse_ratio of its length
  // (and two patches at least), to the exemplars themselves.
  int levels = 1;
  while (levels < 20 && std::pow(o.pyramid_factor, levels) >= o.coarse_ratio &&
         shortest * std::pow(o.pyramid_factor, levels) >= 2 * p) {
    ++levels;
  }
  std::mt19937_64 rng(o.seed);
  // Guided, the output need not use every exemplar patch (completeness), only those that move as the guide does.
  const float alpha = guided ? std::numeric_limits<float>::infinity() : static_cast<float>(o.alpha);
  Features syn;
  std::vector<int> nn;
  Features keys;
  std::vector<std::pair<int, int>> key_origin;
  for (int level = levels - 1; level >= 0; --level) {
    const double f = std::pow(o.pyramid_factor, level);
    std::vector<Features> ex_level;
    for (const Features& e : ex) ex_level.push_back(resample(e, std::max(2 * p, static_cast<int>(std::lround(e.rows() * f)))));
    const int L = std::max(2 * p, static_cast<int>(std::lround(frames * f)));
    key_origin.clear();
    keys = patches(ex_level, p, false, &key_origin);
    const Features guide_level = guided ? resample(guide_x, L) : Features();
    if (guided && syn.rows() == 0) {
      syn = guide_level;  // its joint rotations are not looked at: the first match is by the held channels
    } else if (syn.rows() == 0) {
      // Random exemplar pieces of one to two patches, end to end: where the coarse matching starts.
      syn.resize(L, C);
      std::uniform_int_distribution<int> which(0, static_cast<int>(ex_level.size()) - 1);
      for (int t = 0; t < L;) {
        const Features& e = ex_level[which(rng)];
        const int len = std::min<int>(L - t, std::uniform_int_distribution<int>(p, 2 * p)(rng));
        const int from = std::uniform_int_distribution<int>(0, static_cast<int>(e.rows()) - len)(rng);
        syn.middleRows(t, len) = e.middleRows(from, len);
        t += len;
      }
    } else {
      syn = resample(syn, L);
    }
    const bool reduce = o.pca_dims > 0 && o.pca_dims < keys.cols() && o.pca_dims < keys.rows();
    const Basis basis = reduce ? principal_axes(keys, o.pca_dims) : Basis{};
    const Features reduced_keys = reduce ? project_patches(ex_level, p, false, basis, threads) : Features();
    const std::vector<char> still = o.seam_cost > 0 ? still_keys(reduce ? reduced_keys : keys, key_origin) : std::vector<char>();
    for (int it = 0; it < o.iterations; ++it) {
      for (int c : held) syn.col(c) = guide_level.col(c);
      if (guided && it == 0 && level == levels - 1) {
        // The first match by the root's path alone (Motion2Motion matches by the corresponding
        // parts only): its speed, turn and height choose the kind of patch, not the guide's own
        // joint rotations (a rough retarget's), nor its contacts, by which a foot out of step
        // would cost more than standing still; they set the phase in the matches after.
        auto held_of = [&](const Features& x) {
          Features y(x.rows(), static_cast<Eigen::Index>(path_channels));
          for (size_t k = 0; k < path_channels; ++k) y.col(static_cast<Eigen::Index>(k)) = x.col(held[k]);
          return y;
        };
        std::vector<Features> ex_held;
        for (const Features& e : ex_level) ex_held.push_back(held_of(e));
        nn = nearest_of(patch_distances(patches({held_of(syn)}, p, o.loop), patches(ex_held, p, false), alpha, threads));
        syn = vote(keys, nn, L, p, C, o.loop);
        continue;
      }
      const Features queries = reduce ? project_patches({syn}, p, o.loop, basis, threads) : patches({syn}, p, o.loop);
      const Eigen::MatrixXf d = patch_distances(queries, reduce ? reduced_keys : keys, alpha, threads);
      nn = o.seam_cost > 0 ? coherent_keys(d, key_origin, still, o.seam_cost, o.loop) : nearest_of(d);
      if (o.copy_runs && level == 0 && it == o.iterations - 1) break;  // the output is copied from these runs below, not voted
      syn = vote(keys, nn, L, p, C, o.loop);
    }
  }

  // The patch starting at each frame (past the last one: the last) and the frame's place in it.
  std::vector<std::pair<int, int>> sources(frames);
  const int queries = static_cast<int>(nn.size());
  for (int t = 0; t < frames; ++t) {
    const int i = std::min(t, queries - 1);
    sources[t] = {key_origin[nn[i]].first, key_origin[nn[i]].second + t - i};
  }
  // Copied runs are laid end to end in their own heading frames, each run on from where the one
  // before left the root (world channels cross-faded between runs heading apart spin the body).
  Features copied;
  if (o.copy_runs) {
    std::vector<Features> runs_from;
    for (const motion::Motion& e : exemplars) runs_from.push_back(with_contacts(e, true, true));
    copied = copy_runs(runs_from, sources, std::max(1, static_cast<int>(std::lround(o.seam_blend_s * first.fps()))), o.loop);
  }

  // Back to a motion: rotations from 6D, the root's path integrated from its velocity.
  Synthesis out;
  motion::Motion& m = out.motion;
  m = motion::rest_motion(first.skeleton, frames, first.frame_time_s);
  // A channel in its own units, and where the contacts start, copied or voted.
  auto value = [&](int t, int c) -> double {
    if (o.copy_runs) return copied(t, c);
    return scale[c] > 0 ? syn(t, c) / scale[c] + mean[c] : mean[c];
  };
  const int contacts_at = o.copy_runs ? rotation_end + 1 : contact_begin;
  out.feet = feet;
  out.contact.assign(feet.size() * frames, 0);
  for (size_t k = 0; k < feet.size(); ++k)
    for (int t = 0; t < frames; ++t) out.contact[k * frames + t] = value(t, contacts_at + static_cast<int>(k)) > 0.5;
  // The heading: guided, the guide's (the root travels its path exactly; the rest is the
  // exemplars'); copied, the runs' turns summed from where the first run starts; voted, in the
  // world rotation itself.
  std::vector<double> yaw(frames, 0.0);
  if (guided) {
    yaw = heading_yaw_rad(guide_motion);
  } else if (o.copy_runs) {
    std::vector<double> turn(frames);
    double total = 0;
    for (int t = 0; t < frames; ++t) total += turn[t] = value(t, rotation_end);
    if (o.loop) {  // a loop turns whole turns only, so that its end heads where its start does
      const double off = total - 2 * motion::kPi * std::round(total / (2 * motion::kPi));
      for (double& v : turn) v -= off / frames;
    }
    yaw[0] = travel_heading_yaw_rad(exemplars[sources[0].first])[sources[0].second];
    for (int t = 1; t < frames; ++t) yaw[t] = yaw[t - 1] + turn[t - 1];
  }
  const bool local = guided || o.copy_runs;
  for (int t = 0; t < frames; ++t) {
    for (int j = 0; j < J; ++j) {
      std::array<double, 6> r;
      for (int k = 0; k < 6; ++k) r[k] = o.copy_runs ? copied(t, kRootChannels + 6 * j + k) : syn(t, kRootChannels + 6 * j + k);
      m.rotation(t, j) = local && j == 0 ? motion::normalize(motion::mul(yaw_turn(yaw[t]), motion::from_6d(r))) : motion::from_6d(r);
      if (j > 0) m.translation(t, j) = first.translation(0, j);  // position channels below the root: as the first frame
    }
    if (guided) {
      const motion::Vec3& g = guide_motion.root_position(t);
      m.translation(t, 0) = {g.x(), value(t, 1), g.z()};
    } else if (t == 0) {
      const motion::Vec3& p0 = o.copy_runs ? exemplars[sources[0].first].root_position(sources[0].second) : first.root_position(0);
      m.translation(t, 0) = {p0.x(), value(t, 1), p0.z()};
    } else if (o.copy_runs) {  // each frame's step to the next, in its heading frame
      const motion::Vec3 step = motion::rotate(yaw_turn(yaw[t - 1]), motion::Vec3(value(t - 1, 0), 0, value(t - 1, 2)));
      m.translation(t, 0) = {m.root_position(t - 1).x() + step.x(), value(t, 1), m.root_position(t - 1).z() + step.z()};
    } else {
      m.translation(t, 0) = {m.root_position(t - 1).x() + value(t, 0), value(t, 1), m.root_position(t - 1).z() + value(t, 2)};
    }
  }
  out.source_frame = sources;
  if (o.copy_runs)
    for (int t = 1; t < frames; ++t)
      out.summary.seams += !(sources[t].first == sources[t - 1].first && sources[t].second - sources[t - 1].second >= 0 &&
                             sources[t].second - sources[t - 1].second <= 1);
  std::vector<std::vector<char>> used;
  for (const motion::Motion& e : exemplars) used.emplace_back(e.frame_count(), 0);
  int covered = 0;
  for (int i : nn) {
    const auto [clip, from] = key_origin[i];
    for (int k = 0; k < p; ++k) {
      char& u = used[clip][std::min(from + k, static_cast<int>(used[clip].size()) - 1)];
      covered += !u, u = 1;
    }
  }
  out.summary.coverage = static_cast<double>(covered) / total;
  if (resampled) {  // back to the exemplars' rate; which frame each came from, by time
    const double ratio = rate / m.fps();
    if (o.loop) {  // the period ends where it starts again: frame 0 once more, a step on, to resample up to it
      const int F = m.frame_count();
      const motion::Vec3 step = m.root_position(F - 1) - m.root_position(F - 2);
      for (int j = 0; j < J; ++j) m.rotations.push_back(m.rotation(0, j));
      m.translations.push_back({m.root_position(F - 1).x() + step.x(), m.translation(0, 0).y(), m.root_position(F - 1).z() + step.z()});
      for (int j = 1; j < J; ++j) m.translations.push_back(m.translation(0, j));
    }
    m = motion::resample(m, rate);
    if (m.frame_count() > wanted) m = motion::crop(m, 0, wanted);
    std::vector<std::pair<int, int>> at_rate(m.frame_count());
    for (int t = 0; t < m.frame_count(); ++t) {
      const auto [clip, frame] = out.source_frame[std::min<int>(static_cast<int>(t / ratio), frames - 1)];
      at_rate[t] = {clip, std::min(static_cast<int>(std::lround(frame * ratio)), given[clip].frame_count() - 1)};
    }
    out.source_frame = std::move(at_rate);
    std::vector<uint8_t> contact(feet.size() * m.frame_count());
    for (size_t k = 0; k < feet.size(); ++k)
      for (int t = 0; t < m.frame_count(); ++t)
        contact[k * m.frame_count() + t] = out.contact[k * frames + std::min<int>(static_cast<int>(t / ratio), frames - 1)];
    out.contact = std::move(contact);
  }
  if (guided && m.frame_count() > wanted) {  // the guide's span, not its padding
    const int F = m.frame_count();
    m = motion::crop(m, 0, wanted);
    out.source_frame.resize(wanted);
    std::vector<uint8_t> contact(feet.size() * wanted);
    for (size_t k = 0; k < feet.size(); ++k)
      for (int t = 0; t < wanted; ++t) contact[k * wanted + t] = out.contact[k * F + t];
    out.contact = std::move(contact);
  }
  for (auto& [clip, frame] : out.source_frame) frame += lead[clip];  // in the exemplars as given
  out.summary.frames = m.frame_count();
  out.summary.levels = levels;
  out.summary.exemplar_frames = 0;
  for (const motion::Motion& e : input) out.summary.exemplar_frames += e.frame_count();
  out.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

Synthesis synthesize(const std::vector<motion::Motion>& exemplars, const SynthesisOptions& options) {
  return run_synthesis(exemplars, options, {});
}

Synthesis synthesize_guided(const std::vector<motion::Motion>& exemplars, const motion::Motion& guide, const SynthesisOptions& options,
                            const GuideOptions& guide_options) {
  const double guide_weight = guide_options.weight;
  if (!exemplars.empty()) {
    const std::string differs = skeleton_difference(guide.skeleton, exemplars[0].skeleton);
    if (!differs.empty()) throw motion::Error("synthesize: the guide is on another skeleton (" + differs + ")");
  }
  if (options.loop) throw motion::Error("synthesize: a guided synthesis cannot loop (it follows its guide)");
  if (!(guide_weight > 0)) throw motion::Error("synthesize: the guide's weight must be above 0");
  // A guide shorter than two patches (a one-stride loop) is matched with patches half its length.
  SynthesisOptions o = options;
  if (!exemplars.empty() && guide.frame_count() > 1) {
    const double rate = o.fps > 0 && exemplars[0].fps() > 1.25 * o.fps ? o.fps : exemplars[0].fps();
    const int frames = static_cast<int>(std::floor((guide.frame_count() - 1) * guide.frame_time_s * rate)) + 1;
    const int fit = (frames / 2) % 2 == 1 ? frames / 2 : frames / 2 - 1;
    if (fit >= 3) o.patch_frames = std::min(o.patch_frames, fit);
  }
  return run_synthesis(exemplars, o, {&guide, guide_options});
}

motion::Motion path_guide(const motion::Motion& path, const std::vector<motion::Motion>& exemplars) {
  if (exemplars.empty()) throw motion::Error("synthesize: give at least one exemplar");
  if (path.frame_count() < 2) throw motion::Error("--keep-root-path: the path clip has fewer than two frames");
  // The travel direction, over half a second either side; held where the path stands still.
  auto travel_yaw = [](const motion::Motion& m, std::vector<char>* moving) {
    const int F = m.frame_count(), half = std::max(1, static_cast<int>(std::lround(0.25 * m.fps())));
    std::vector<double> yaw(F, 0.0);
    moving->assign(F, 0);
    for (int f = 0; f < F; ++f) {
      const int a = std::max(0, f - half), b = std::min(F - 1, f + half);
      const motion::Vec3 d = m.root_position(b) - m.root_position(a);
      const double speed = std::hypot(d.x(), d.z()) / std::max(1e-9, (b - a) * m.frame_time_s);
      (*moving)[f] = speed > 0.05;
      yaw[f] = (*moving)[f] ? std::atan2(d.x(), d.z()) : (f > 0 ? yaw[f - 1] : 0.0);
    }
    for (int f = F - 2; f >= 0; --f)  // the start, before the first step, faces the first step's way
      if (!(*moving)[f] && (*moving)[f + 1]) yaw[f] = yaw[f + 1];
    return yaw;
  };
  // The exemplars' rig: how its root's heading (twist about up) sits from its direction of travel.
  double s = 0, c = 0;
  for (const motion::Motion& e : exemplars) {
    std::vector<char> moving;
    const std::vector<double> travel = travel_yaw(e, &moving), heading = heading_yaw_rad(e);
    for (int f = 0; f < e.frame_count(); ++f)
      if (moving[f]) s += std::sin(travel[f] - heading[f]), c += std::cos(travel[f] - heading[f]);
  }
  const double offset = s == 0 && c == 0 ? 0.0 : std::atan2(s, c);
  const motion::Motion& first = exemplars[0];
  double height_m = 0;
  for (int f = 0; f < first.frame_count(); ++f) height_m += first.root_position(f).y() / first.frame_count();
  const motion::Quat upright = motion::mul(yaw_turn(-heading_yaw_rad(first)[0]), first.rotation(0, 0));
  std::vector<char> moving;
  const std::vector<double> yaw = travel_yaw(path, &moving);
  motion::Motion g = motion::rest_motion(first.skeleton, path.frame_count(), path.frame_time_s);
  for (int f = 0; f < path.frame_count(); ++f) {
    for (int j = 1; j < first.joint_count(); ++j) g.rotation(f, j) = first.rotation(0, j), g.translation(f, j) = first.translation(0, j);
    g.rotation(f, 0) = motion::normalize(motion::mul(yaw_turn(yaw[f] - offset), upright));
    g.translation(f, 0) = {path.root_position(f).x(), height_m, path.root_position(f).z()};
  }
  return g;
}

}  // namespace puppetry::synth
