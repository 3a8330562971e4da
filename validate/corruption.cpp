#include "validate/corruption.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "motion/quat.h"

namespace puppetry::validate {

const std::vector<CorruptionKind>& corruption_kinds() {
  static const std::vector<CorruptionKind> kinds = {
      {Corruption::TooFast, "too fast", {"residual_force", "residual_moment", "torque_demand", "friction_demand", "cadence"}},
      {Corruption::RootSliding, "root sliding", {"foot_slip", "skate_ratio"}},
      {Corruption::Sinking, "sinking", {"penetration"}},
      {Corruption::Floating, "floating", {"float"}},
      {Corruption::Jitter, "jitter", {"jitter"}},
      {Corruption::PastJointLimit, "past a joint limit", {"joint_limits"}},
      {Corruption::HeldUp, "held up", {"float", "residual_force"}},
      {Corruption::SlowJump, "slow jump", {"float", "flight_consistency", "residual_force"}},
  };
  return kinds;
}

motion::Motion raise_span(const motion::Motion& motion, int first, int end, double height_m, double ramp_s) {
  motion::Motion m = motion;
  end = std::min(end, m.frame_count());
  const int ramp = std::max(1, static_cast<int>(ramp_s / m.frame_time_s));
  for (int f = std::max(0, first); f < end; ++f) {
    const double in = std::min({1.0, static_cast<double>(f - first) / ramp, static_cast<double>(end - 1 - f) / ramp});
    m.translation(f, 0).y() += height_m * in;
  }
  return m;
}

motion::Motion corrupt(const motion::Motion& clean, const motion::Roles& roles, double leg_m, Corruption kind) {
  motion::Motion m = clean;
  const int frames = m.frame_count();
  const double dt = m.frame_time_s;
  switch (kind) {
    case Corruption::TooFast:
      m.frame_time_s /= 2.5;
      break;
    case Corruption::RootSliding:
      for (int f = 0; f < frames; ++f) m.translation(f, 0).x() += 0.3 * leg_m * std::sin(2 * motion::kPi * f * dt);
      break;
    case Corruption::Sinking:
    case Corruption::Floating:
      for (int f = 0; f < frames; ++f) m.translation(f, 0).y() += kind == Corruption::Sinking ? -0.06 : 0.10;
      break;
    case Corruption::Jitter: {
      std::mt19937 rng(7);
      std::normal_distribution<double> noise(0, 0.005);
      for (int f = 0; f < frames; ++f) m.translation(f, 0) += motion::Vec3(noise(rng), noise(rng), noise(rng));
      break;
    }
    case Corruption::PastJointLimit: {
      const std::vector<int> feet = roles.feet();
      if (feet.empty()) break;
      const std::vector<int> chain = m.skeleton.limb_chain(feet[0]);
      const int knee = chain.size() > 2 ? chain[chain.size() / 2] : feet[0];
      const motion::Quat turn = motion::from_angle_axis(-120 * motion::kDegToRad, motion::Vec3::UnitX());
      for (int f = 0; f < frames; ++f) m.rotation(f, knee) = motion::mul(m.rotation(f, knee), turn);
      break;
    }
    case Corruption::HeldUp:
      m = raise_span(m, 3 * frames / 10, 7 * frames / 10, 0.25 * leg_m, 0.25);
      break;
    case Corruption::SlowJump: {
      const int span = static_cast<int>(1.2 / dt), a = std::max(0, frames / 2 - span / 2);
      for (int f = a; f < std::min(frames, a + span); ++f) m.translation(f, 0).y() += 0.5 * leg_m * std::sin(motion::kPi * (f - a) / span);
      break;
    }
  }
  return m;
}

}  // namespace puppetry::validate
