// Cross-species retargeting without learning: one entry point, pluggable methods.
//   kinematic  the industry baseline (HumanIK, Unreal's IK Retargeter): lengths by the leg-length
//              ratio, time by its square root (equal Froude number), each target chain turned as
//              its source chain turns about the clip's mean pose, IK goals for every foot with the
//              foot locked while it is down, stepped feet the source lacks, whole-skeleton IK.
//   gait       measured gait transfer: the source's gait analysed span by span drives the target's
//              procedural gait generator (gait_transfer.h).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "transfer/body.h"
#include "transfer/correspondence.h"

namespace puppetry::transfer {

struct RetargetOptions {
  std::string method = "kinematic";  // "kinematic", "gait" or a registered method (method_names())
  std::string models;        // neural methods: the folder of trained models (train-transfer's)
  std::string neural_root = "source";  // neural methods: the root travels as the source's, scaled ("source"), or as decoded ("network")
  std::string contacts = "source";  // neural methods: feet locked on the source's stances ("source") or the network's ("own")
  bool froude_time = true;   // time scaled by √(Lt/Ls), dynamic similarity; false: the source's timing kept
  double fps = 0;            // output frame rate; 0: the source's
  double stride_warp = 1;    // scales the target's steps along its heading, on top of the leg-length ratio
  int ik_iterations = 10;    // per frame, per pass
  int threads = 1;           // for the IK (0: every core)
  uint64_t seed = 1;         // the gait method's generator
  // examples method: the target species' example clips (BVH files or folders of them, on the
  // target's topology); "SPECIES=PATH" for one target only. None for a target: its built-in gaits.
  std::vector<std::string> examples;
  void validate() const;     // throws motion::Error naming the field
};

struct FootReport {
  std::string target, driver;  // the target foot and the source foot whose steps it takes
  double delay_cycles = 0;     // > 0: a stepped foot, its driver's steps that many strides later
  int stances = 0;             // locked stance spans in the output
  double duty_factor = 0;
};

struct RetargetSummary {
  std::string method;
  double length_scale = 1;   // target / source leg length
  double time_scale = 1;     // target / source durations
  int frames = 0;
  double seconds = 0, fps = 0;
  double source_froude = 0;  // from the source's path speed
  std::string pattern;       // the target gait pattern that placed stepped feet ("" when none was needed)
  std::vector<FootReport> feet;
  double ik_mean_miss_m = 0, ik_max_miss_m = 0;
  std::vector<std::string> spans;  // gait method: "0.0-3.2 s walk Fr 0.21 1.8 Hz duty 0.63"
};

struct RetargetResult {
  motion::Motion motion;     // the target's skeleton, meters, Y-up, floor at y = 0
  RetargetSummary summary;
};

// `source` canonical (normalised, leading jump frames cut), `source_body` its body (body_of_clip).
// Throws motion::Error for a source with no feet, one too short for a stride, or bad options.
RetargetResult retarget(const motion::Motion& source, const Body& source_body, const Body& target,
                        const Correspondence& correspondence, const RetargetOptions& options);

// The methods' names, for help and errors: the two here and those registered.
std::vector<std::string> method_names();
// The neural methods (retarget/), registered by the binaries that link the networks.
const std::vector<std::string>& neural_method_names();
using MethodFunction = std::function<RetargetResult(const motion::Motion& source, const Body& source_body, const Body& target,
                                                    const Correspondence& correspondence, const RetargetOptions& options)>;
void register_method(const std::string& name, MethodFunction method);

// The kinematic method alone.
RetargetResult retarget_kinematic(const motion::Motion& source, const Body& source_body, const Body& target,
                                  const Correspondence& correspondence, const RetargetOptions& options);

// Minimum source length: half a second, the shortest stride any built-in creature takes.
constexpr double kMinSourceSeconds = 0.5;

}  // namespace puppetry::transfer
