// Internal to the gait generator: the body's ground path and each foot's stance plan.
#pragma once
#include <vector>

#include "models/creature.h"
#include "models/gait.h"

namespace puppetry::models {

using motion::Vec3;

// Speed profile, heading and position on the floor of the body, sampled finely and interpolated.
// Before a start and after a stop the body stands still; without them it moves on at constant speed.
// A stop leaves `settle_s` at the end for the feet to come down.
class BodyPath {
 public:
  BodyPath(const GaitOptions& options, double speed_m_s, double settle_s, double t_min_s, double t_max_s);
  double speed_factor(double t_s) const;  // 0 standing … 1 at full speed
  Vec3 position(double t_s) const;        // on the floor (y = 0); position(0) = origin
  double heading_rad(double t_s) const;   // heading(0) = 0, facing +Z

 private:
  double t_min_s_ = 0, dt_s_ = 0, ramp_s_ = 1, stop_at_s_ = 0;
  bool start_ = false, stop_ = false;
  std::vector<Vec3> positions_;
  std::vector<double> headings_;
};

struct Stance {
  double on_s = 0, off_s = 0;   // touchdown and liftoff
  Vec3 plant = Vec3::Zero();    // the foot's ground point
  double yaw_rad = 0;           // its heading while planted
};

// A foot's stances in time order. Consecutive stances on the same spot merge (standing still).
std::vector<Stance> plan_stances(const GaitSpec& spec, const GaitOptions& options, const BodyPath& path, int leg,
                                 const Vec3& neutral_body, double stride_hz, double duty_factor, double stride_m,
                                 double leg_length_m);

// Deterministic noise in [-1, 1] from a seed and two indices.
double seeded_noise(uint64_t seed, uint64_t a, uint64_t b);

}  // namespace puppetry::models
