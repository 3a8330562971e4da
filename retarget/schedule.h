// What every trainer here shares: a generator per step, so a resumed run draws what the
// uninterrupted one would have, and the cosine learning-rate schedule.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace puppetry::retarget {

// A generator for one (epoch, batch) of training.
inline std::mt19937_64 rng_for(unsigned long long seed, int epoch, int batch) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), static_cast<uint32_t>(epoch),
                    static_cast<uint32_t>(batch + 1)};
  return std::mt19937_64(seq);
}

// Cosine from `rate` down to `rate × final_fraction` as `progress` goes from 0 to 1 (clamped).
inline double cosine_rate(double rate, double final_fraction, double progress) {
  const double t = std::clamp(progress, 0.0, 1.0), low = rate * final_fraction;
  return low + (rate - low) * 0.5 * (1 + std::cos(M_PI * t));
}

}  // namespace puppetry::retarget
