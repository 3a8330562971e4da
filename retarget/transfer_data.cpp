#include "retarget/transfer_data.h"

#include <cmath>
#include <cstdio>

#include "metrics/gait_timing.h"
#include "models/gait.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "transfer/analysis.h"

namespace puppetry::retarget {

namespace {

constexpr double kG = 9.81;

double frac(double x) { return x - std::floor(x); }

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

motion::Motion paced(motion::Motion m, double time_scale, double fps) {
  m.frame_time_s *= time_scale;
  return motion::resample(m, fps);
}

}  // namespace

void ProceduralPairOptions::validate() const {
  if (seeds.empty()) throw motion::Error("pairs: no seeds given");
  if (!(seconds >= 1 && seconds <= 600)) throw motion::Error("pairs: seconds must be within 1..600");
  if (!(fps >= 10 && fps <= 240)) throw motion::Error("pairs: fps must be within 10..240");
  for (double y : yaw_rates_deg_s)
    if (!(std::abs(y) <= 180)) throw motion::Error("pairs: yaw rates must be within ±180 degrees per second");
}

std::vector<double> training_froudes(const models::GaitSpec& gait) {
  switch (gait.gait_class) {
    case models::GaitClass::Walk: return {0.08, 0.14, 0.2, 0.3, 0.4, 0.55};
    case models::GaitClass::Trot: return {0.4, 0.65, 0.9, 1.3};
    case models::GaitClass::Run: return {1.0, 1.5, 2.2, 3.0};
    default: return {};
  }
}

std::vector<PairedClip> procedural_pairs(const models::Creature& source, const models::Creature& target,
                                         const ProceduralPairOptions& o) {
  o.validate();
  const double ls = source.leg_length_m, lt = target.leg_length_m;
  const double ts = std::sqrt(lt / ls);
  std::vector<PairedClip> pairs;
  for (uint64_t seed : o.seeds) {
    const double phase = frac(0.3 * static_cast<double>(seed));
    for (const models::GaitSpec& spec : models::gaits_for(source.plan.kind)) {
      const std::vector<double> froudes = spec.stepping ? training_froudes(spec) : std::vector<double>{0};
      const std::vector<double> yaws = spec.stepping ? o.yaw_rates_deg_s : std::vector<double>{0};
      for (double froude : froudes) {
        for (size_t y = 0; y < yaws.size(); ++y) {
          const models::GaitSpec* tspec = nullptr;
          try {
            tspec = spec.stepping ? &transfer::gait_for(target.plan.kind, froude, spec.duty_factor >= transfer::kWalkingDutyFactor)
                                  : &models::find_gait(target.plan.kind, models::gait_class_name(spec.gait_class));
          } catch (const motion::Error&) {
            continue;  // a standing gait the target lacks (a hexapod does not sit)
          }
          models::GaitOptions a;
          a.gait = spec.name;
          if (spec.stepping) a.froude = froude;
          a.phase = phase;
          a.seconds = o.seconds;
          a.fps = 60;
          a.yaw_rate_rad_s = yaws[y] * M_PI / 180;
          a.seed = seed;
          a.start = a.stop = spec.stepping && y == 1 && seed % 3 == 2;
          models::GaitOptions b = a;
          b.gait = tspec->name;
          if (o.aligned) {
            b.seconds = o.seconds * ts;
            b.yaw_rate_rad_s = a.yaw_rate_rad_s / ts;
          } else {
            b.phase = frac(phase + 0.37 * static_cast<double>(seed + 1));
          }
          PairedClip p;
          p.name = spec.name + (spec.stepping ? "_fr" + fixed(froude, 2) + "_yaw" + fixed(yaws[y], 0) : "") + "_s" + std::to_string(seed);
          p.source = models::generate_gait(source, a).motion;
          p.source = o.aligned ? paced(p.source, ts, o.fps) : motion::resample(p.source, o.fps);
          p.target = motion::resample(models::generate_gait(target, b).motion, o.fps);
          const int frames = std::min(p.source.frame_count(), p.target.frame_count());
          p.source = motion::crop(p.source, 0, frames), p.target = motion::crop(p.target, 0, frames);
          pairs.push_back(std::move(p));
        }
      }
    }
  }
  return pairs;
}

torch::Tensor frame_condition(const motion::Motion& motion, const motion::Roles& roles, double leg_length_m) {
  const int F = motion.frame_count();
  torch::Tensor c = torch::zeros({4, F});
  auto a = c.accessor<float, 2>();
  const motion::ContactLabels labels = motion::label_contacts(motion, roles);
  transfer::StrideClock clock;
  if (!labels.feet.empty()) clock = transfer::stride_clock(labels, 0, motion.frame_time_s, 1.0);
  const std::vector<motion::Vec3> path = metrics::smoothed_path(motion, 0.5);
  for (int f = 0; f < F; ++f) {
    const double on = clock.stepping ? 1.0 : 0.0;
    const double phi = clock.stepping ? 2 * M_PI * clock.phase[f] : 0;
    const int f0 = std::max(0, f - 1), f1 = std::min(F - 1, f + 1);
    const double v = f1 > f0 ? (path[f1] - path[f0]).norm() / ((f1 - f0) * motion.frame_time_s) : 0;
    a[0][f] = static_cast<float>(on * std::sin(phi));
    a[1][f] = static_cast<float>(on * std::cos(phi));
    a[2][f] = static_cast<float>(on);
    a[3][f] = static_cast<float>(std::log(v * v / (kG * leg_length_m) + 0.01));
  }
  return c;
}

torch::Tensor latent_condition(const torch::Tensor& frame_condition, int n) {
  const int64_t F = frame_condition.size(1), L = F / n;
  if (L * n != F) throw motion::Error("latent condition: frames are not a multiple of the latent step");
  const torch::Tensor blocks = frame_condition.narrow(1, 0, L * n).view({4, L, n});  // [4, L, n]
  const torch::Tensor phase = blocks.narrow(0, 0, 2).permute({2, 0, 1}).reshape({2 * n, L});  // frame-major: sin, cos per frame
  return torch::cat({phase, blocks.select(0, 2).select(1, n / 2).unsqueeze(0), blocks.select(0, 3).mean(1, true).transpose(0, 1).reshape({1, L})}, 0);
}

}  // namespace puppetry::retarget
