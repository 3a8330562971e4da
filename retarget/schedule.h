// What every trainer here shares: a generator per step, so a resumed run draws what the
// uninterrupted one would have, and the cosine learning-rate schedule over the run.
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

// How far through its run a trainer is, 0 to 1: by epochs, by time when training by minutes (the
// later of the two with both). Not by a plan of epochs re-estimated from each epoch's time: an
// epoch that ran faster raised the planned count and the rate with it, and a run diverged.
inline double run_progress(int epochs, double minutes, int epoch, int batch, int batches, double elapsed_s) {
  double done = 0;
  if (epochs > 0) done = (epoch + static_cast<double>(batch) / std::max(1, batches)) / epochs;
  if (minutes > 0) done = std::max(done, elapsed_s / (minutes * 60));
  return std::min(1.0, done);
}

}  // namespace puppetry::retarget
