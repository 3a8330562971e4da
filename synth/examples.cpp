#include "synth/examples.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/normalise.h"
#include "motion/roles.h"
#include "synth/feet.h"
#include "synth/genmm.h"

namespace puppetry::synth {

namespace {

namespace fs = std::filesystem;

constexpr double kExampleFps = 30;  // the rate the examples are kept at: synthesis matches at 30 fps

// Each gait of the creature for 8 s, and its default gait turning either way.
std::vector<motion::Motion> builtin_examples(const transfer::Body& target) {
  if (!target.creature) {
    throw motion::Error(target.name + ": the examples method needs the target's example clips (--examples FILE|DIR): it is not a "
                        "built-in creature with gaits of its own");
  }
  std::vector<models::GaitOptions> runs;
  for (const models::GaitSpec& g : models::gaits_for(target.creature->plan.kind)) {
    models::GaitOptions o;
    o.gait = g.name;
    runs.push_back(o);
  }
  for (double yaw_rate : {0.5, -0.5}) {
    models::GaitOptions o = runs.front();
    o.yaw_rate_rad_s = yaw_rate;
    runs.push_back(o);
  }
  std::vector<motion::Motion> out;
  for (models::GaitOptions& o : runs) {
    o.seconds = 8, o.fps = kExampleFps;
    out.push_back(models::generate_gait(*target.creature, o).motion);
  }
  return out;
}

// A real clip of the target's species on the target's rig: its bones' directions kept, and its
// stance feet, which slide once the legs' proportions change, held where they land (by its own
// contacts, labelled before the move, while they are true).
motion::Motion onto_target(const motion::Motion& clip, const transfer::Body& target) {
  const motion::Roles roles = motion::detect_roles(clip);
  const motion::ContactLabels labels = motion::label_contacts(clip, roles);
  motion::Motion m = motion::pose_onto(clip, target.skeleton);
  lock_feet(m, target, labels.feet, labels.contact, 1, false);
  return m;
}

std::vector<motion::Motion> load_examples(const transfer::Body& target, const std::vector<std::string>& examples) {
  std::vector<std::string> paths;
  for (const std::string& entry : examples) {
    const size_t eq = entry.find('=');
    const bool named = eq != std::string::npos && !fs::exists(entry);
    if (named && entry.substr(0, eq) != target.name) continue;  // another target's
    paths.push_back(named ? entry.substr(eq + 1) : entry);
  }
  std::vector<std::string> files;
  try {
    files = motion::bvh_files(paths);
  } catch (const motion::Error& e) {
    throw motion::Error(std::string("--examples ") + e.what());
  }
  if (files.empty()) return builtin_examples(target);
  std::vector<motion::Motion> out;
  for (const std::string& f : files) {
    try {
      out.push_back(onto_target(motion::resample(motion::normalise(motion::read_bvh(f)), kExampleFps), target));
    } catch (const motion::Error& e) {
      throw motion::Error("--examples " + f + ": " + e.what() + " (the examples must be of the target's topology, " + target.name + ")");
    }
  }
  return out;
}

// The contact rows of `s` (at its own rate) at `frames` frames of `fps`, by time.
std::vector<uint8_t> contacts_at(const Synthesis& s, int frames, double fps) {
  const int from = s.motion.frame_count();
  std::vector<uint8_t> out(s.feet.size() * frames, 0);
  for (size_t k = 0; k < s.feet.size(); ++k) {
    for (int t = 0; t < frames; ++t) {
      const int f = std::min(from - 1, static_cast<int>(std::lround(t / fps * s.motion.fps())));
      out[k * frames + t] = s.contact[k * from + f];
    }
  }
  return out;
}

}  // namespace

std::shared_ptr<const std::vector<motion::Motion>> target_examples(const transfer::Body& target, const std::vector<std::string>& examples) {
  // Loaded once per target and list: eval-retarget asks for them for every clip, from its threads.
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const std::vector<motion::Motion>>> cache;
  std::string key = target.name;
  for (const std::string& e : examples) key += "|" + e;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[key];
  if (!slot) slot = std::make_shared<const std::vector<motion::Motion>>(load_examples(target, examples));
  return slot;
}

transfer::RetargetResult retarget_examples(const motion::Motion& source, const transfer::Body& source_body, const transfer::Body& target,
                                           const transfer::Correspondence& correspondence, const transfer::RetargetOptions& options) {
  transfer::RetargetOptions kinematic = options;
  kinematic.method = "kinematic";
  const transfer::RetargetResult guide = transfer::retarget_kinematic(source, source_body, target, correspondence, kinematic);
  const std::shared_ptr<const std::vector<motion::Motion>> examples = target_examples(target, options.examples);
  SynthesisOptions so;  // no seed: a guided synthesis starts from its guide, not from random pieces
  so.threads = options.threads;
  // Each patch its nearest and each frame the mean of its patches, as eval-retarget measured this
  // method; coherent matching and copied runs are not measured on retargets yet.
  so.seam_cost = 0, so.copy_runs = false;
  const Synthesis s = synthesize_guided(*examples, guide.motion, so);
  transfer::RetargetResult out;
  out.motion = motion::resample(s.motion, guide.motion.fps());
  if (out.motion.frame_count() > guide.motion.frame_count()) out.motion = motion::crop(out.motion, 0, guide.motion.frame_count());
  const std::vector<uint8_t> contact = contacts_at(s, out.motion.frame_count(), out.motion.fps());
  const motion::IkSummary ik = lock_feet(out.motion, target, s.feet, contact, options.threads, false);
  out.summary = guide.summary;
  out.summary.method = "examples";
  out.summary.feet.clear();  // the guide's locking, not this one's
  out.summary.frames = out.motion.frame_count();
  out.summary.ik_mean_miss_m = ik.mean_miss_m, out.summary.ik_max_miss_m = ik.max_miss_m;
  return out;
}

void register_examples_method() { transfer::register_method("examples", retarget_examples); }

}  // namespace puppetry::synth
