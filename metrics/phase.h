// Gait phase: where each foot is in its stride cycle. Per window of a few strides, a Ceres fit of
// a·sin(2π(f·t + φ)) + b to every foot's contact signal, with one f for all feet, started from the
// strongest bin of their discrete Fourier transforms. Relative phases then name the nearest
// canonical gait, and two clips' contact patterns are compared after stride normalisation.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::metrics {

// Where a foot sits on the body: its side and its place in that side's row of feet.
struct FootPlace {
  int side = 0;             // 0 left, 1 right, -1 on the midline
  int rank_from_front = 0;  // 0: the foremost foot of its side
  int rank_from_back = 0;   // 0: the hindmost
};
// `feet` are joints of `motion` (canonical: facing +Z, left is +X); sides from `roles` where they say.
std::vector<FootPlace> foot_places(const motion::Motion& motion, const motion::Roles& roles, const std::vector<int>& feet);

struct SinusoidFit {
  double frequency_hz = 0;
  std::vector<double> amplitude, phase_cycles, offset;  // per foot: y ≈ a·sin(2π(f·t + φ)) + b, a ≥ 0
  double r2 = 0;                                        // share of the signals' variance the fit explains
};
// One window of signals [foot][frame] sampled every `frame_time_s`; frequencies searched in
// [min_hz, max_hz]. Signals with no variance get amplitude 0.
SinusoidFit fit_sinusoids(const std::vector<std::vector<double>>& signals, double frame_time_s, double min_hz = 0.4,
                          double max_hz = 5.0);

struct GaitPhase {
  bool valid = false;                       // at least one window where every foot steps and the fit holds
  int windows = 0, fitted_windows = 0;
  double frequency_hz = 0;                  // median over the fitted windows
  double fit_r2 = 0;                        // mean over the fitted windows
  std::vector<double> relative_cycles;      // per foot: its mid-stance after foot 0's, in cycles [0, 1)
  std::vector<std::vector<double>> window_relative_cycles;  // the same per fitted window
  std::string nearest_gait;                 // "" when the feet do not pair up left and right
  double distance_cycles = 0;               // RMS distance of relative_cycles to that gait's pattern
};
// `contact` is [frame * feet + foot] (1 in contact).
GaitPhase analyse_phase(const std::vector<uint8_t>& contact, int feet, double frame_time_s,
                        const std::vector<FootPlace>& places);

struct GaitPattern {
  std::string name;
  std::vector<double> touchdown_cycles;  // per foot
};
// The canonical patterns for these feet (walk, trot, pace, bound, gallops, tripod, wave, …); none
// unless every foot has a side and both sides have as many.
std::vector<GaitPattern> canonical_patterns(const std::vector<FootPlace>& places);

// The common shift (cycles) that best lines `b` up with `a`: the circular mean of a − b.
double best_shift_cycles(const std::vector<double>& a, const std::vector<double>& b);
// RMS circular distance between two phase vectors after that shift, in cycles.
double phase_distance_cycles(const std::vector<double>& a, const std::vector<double>& b);

// Max over lags of the mean normalised cross-correlation between the target's and the source's
// contact signals of matching feet (same side, same rank from the back: a human's feet meet a
// dog's hind paws), each resampled on its own stride cycles. nullopt when no foot pair steps or
// less than a stride is in common.
std::optional<double> contact_correlation(const std::vector<uint8_t>& target_contact, const std::vector<FootPlace>& target_places,
                                          double target_frame_time_s, double target_stride_hz,
                                          const std::vector<uint8_t>& source_contact, const std::vector<FootPlace>& source_places,
                                          double source_frame_time_s, double source_stride_hz);

}  // namespace puppetry::metrics
