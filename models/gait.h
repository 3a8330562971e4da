// Procedural gaits for any creature whose legs are known: idle, walk, trot/jog, canter, gallop,
// run, tripod, wave and sit, with turning, start and stop. Feet follow planned footholds through
// analytic IK, so a planted foot does not move and nothing goes under the floor.
#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "models/creature.h"
#include "motion/motion.h"

namespace puppetry::models {

// What a gait corresponds to across species: pairs are matched by class.
enum class GaitClass { Idle, Walk, Trot, Run, Sit };
const char* gait_class_name(GaitClass c);  // "idle", "walk", "trot", "run", "sit"

struct GaitSpec {
  std::string name;
  GaitClass gait_class = GaitClass::Walk;
  std::string description;
  bool stepping = true;             // idle and sit keep every foot planted
  double froude = 0.25;             // default Froude number v² / (g × leg length)
  double duty_factor = 0.6;         // default fraction of a stride each foot is down
  std::vector<double> touchdown;    // per leg (body-plan order), the phase of its touchdown, in cycles
  double step_height = 0.1;         // default swing height, × leg length
  double bob = 0.02;                // vertical bob amplitude (unless bouncing) and a biped's sway, × leg length
  int bob_beats = 2;                // bobs per stride
  bool vaulting = true;             // highest at mid-stance (walks) rather than lowest (canter, gallop)
  bool bouncing = false;            // symmetric runs: height from the footfalls' forces, falling freely
                                    // between them, instead of the bob
  double crouch = 0;                // mean lowering of the body while moving, × leg length
  double lean_rad = 0;              // forward lean of the trunk
  double spine_flex_rad = 0;        // spine flexion/extension per stride (gallop)
  double arm_swing_rad = 0;         // biped arm swing amplitude
  double elbow_rad = 0;             // biped elbow flexion
};

// The gaits a body kind knows, in a stable order (the first is the default).
const std::vector<GaitSpec>& gaits_for(BodyKind kind);
// By gait name, or by class name ("trot" on a biped gives "jog"). Throws motion::Error listing the choices.
const GaitSpec& find_gait(BodyKind kind, const std::string& name_or_class);

// The stride frequency dynamic similarity predicts at a speed, Alexander (1984): the relative
// stride length λ/leg ≈ 2.3·Fr^0.3 across mammals, Fr = v²/(g·leg). 0 at rest.
double similar_stride_hz(double speed_m_s, double leg_m);

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

struct GaitOptions {
  std::string gait = "walk";
  double froude = kUnset;          // give froude or speed_m_s, not both; default: the gait's
  double speed_m_s = kUnset;
  double stride_hz = kUnset;       // default: stride length 2.3 × Fr^0.3 × leg length (Alexander 1984)
  double duty_factor = kUnset;     // default: the gait's
  double step_height_m = kUnset;   // default: the gait's × leg length
  double phase = 0;                // gait phase at t = 0, in cycles (0: the first leg touches down)
  double seconds = 10;
  double fps = 60;
  double yaw_rate_rad_s = 0;       // turning (positive: to the left, counter-clockwise seen from above)
  bool start = false;              // accelerate from standing
  bool stop = false;               // come to rest before the end
  uint64_t seed = 1;               // small natural variation (foothold, step height, idle rhythm)
  // Throws motion::Error naming the first impossible field.
  void validate() const;
};

struct GaitSummary {
  std::string creature, gait;
  GaitClass gait_class = GaitClass::Walk;
  double leg_length_m = 0, froude = 0, speed_m_s = 0, stride_hz = 0, duty_factor = 0, step_height_m = 0;
  double phase = 0, seconds = 0, fps = 0, yaw_rate_rad_s = 0;
  std::vector<double> touchdown;                             // per leg, cycles
  std::vector<std::vector<std::pair<double, double>>> stances_s;  // per leg: [touchdown, liftoff] times within the clip
  int unreachable_frames = 0;  // frames where a planted foot was out of the leg's reach
};

struct GaitResult {
  motion::Motion motion;
  GaitSummary summary;
};

GaitResult generate_gait(const Creature& creature, const GaitOptions& options);

}  // namespace puppetry::models
