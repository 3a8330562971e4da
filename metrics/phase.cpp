#include "metrics/phase.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "motion/fk.h"

namespace puppetry::metrics {

namespace {

constexpr double kTau = 2 * M_PI;

double wrap01(double c) { return c - std::floor(c); }
double wrap_half(double c) { return c - std::round(c); }  // into [-0.5, 0.5]

// Residuals a·sin(2π(f·t + φ)) + b − y of one foot's samples; parameters {f} and {a, φ, b}.
class SinusoidResidual : public ceres::CostFunction {
 public:
  SinusoidResidual(const std::vector<double>* y, double dt) : y_(y), dt_(dt) {
    set_num_residuals(static_cast<int>(y->size()));
    mutable_parameter_block_sizes()->push_back(1);
    mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    const double f = p[0][0], a = p[1][0], phi = p[1][1], b = p[1][2];
    for (size_t i = 0; i < y_->size(); ++i) {
      const double t = i * dt_, theta = kTau * (f * t + phi), s = std::sin(theta), c = std::cos(theta);
      r[i] = a * s + b - (*y_)[i];
      if (!jac) continue;
      if (jac[0]) jac[0][i] = a * c * kTau * t;
      if (jac[1]) {
        jac[1][3 * i] = s;
        jac[1][3 * i + 1] = a * c * kTau;
        jac[1][3 * i + 2] = 1;
      }
    }
    return true;
  }

 private:
  const std::vector<double>* y_;
  double dt_;
};

// Least-squares a·sin + c·cos + b at a fixed frequency, as amplitude, phase (cycles) and offset.
void linear_fit(const std::vector<double>& y, double dt, double f, double& amplitude, double& phase, double& offset) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d aty = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < y.size(); ++i) {
    const double theta = kTau * f * i * dt;
    const Eigen::Vector3d row(std::sin(theta), std::cos(theta), 1);
    ata += row * row.transpose();
    aty += row * y[i];
  }
  const Eigen::Vector3d x = ata.ldlt().solve(aty);
  amplitude = std::hypot(x[0], x[1]);
  phase = wrap01(std::atan2(x[1], x[0]) / kTau);
  offset = x[2];
}

double circular_mean_cycles(const std::vector<double>& c) {
  double s = 0, k = 0;
  for (double v : c) s += std::sin(kTau * v), k += std::cos(kTau * v);
  return wrap01(std::atan2(s, k) / kTau);
}

}  // namespace

std::vector<FootPlace> foot_places(const motion::Motion& m, const motion::Roles& roles, const std::vector<int>& feet) {
  const motion::Poses rest = motion::forward_kinematics(motion::rest_motion(m.skeleton, 1, m.frame_time_s));
  std::vector<FootPlace> places(feet.size());
  for (size_t k = 0; k < feet.size(); ++k) {
    motion::Side side = motion::Side::Center;
    for (const motion::Effector& e : roles.effectors) {
      if (e.joint == feet[k]) side = e.side;
    }
    const double x = rest.position(0, feet[k]).x();
    if (side == motion::Side::Center && std::abs(x) > 0.01) side = x > 0 ? motion::Side::Left : motion::Side::Right;
    places[k].side = side == motion::Side::Left ? 0 : side == motion::Side::Right ? 1 : -1;
  }
  for (size_t k = 0; k < feet.size(); ++k) {
    for (size_t o = 0; o < feet.size(); ++o) {
      if (o == k || places[o].side != places[k].side) continue;
      const double zk = rest.position(0, feet[k]).z(), zo = rest.position(0, feet[o]).z();
      places[k].rank_from_front += zo > zk || (zo == zk && o < k);
      places[k].rank_from_back += zo < zk || (zo == zk && o > k);
    }
  }
  return places;
}

SinusoidFit fit_sinusoids(const std::vector<std::vector<double>>& signals, double dt, double min_hz, double max_hz) {
  SinusoidFit fit;
  const size_t feet = signals.size(), n = feet ? signals[0].size() : 0;
  if (n < 8) return fit;
  // The strongest frequency over all feet, from their discrete Fourier transforms, refined
  // between bins by a parabola through the peak and its neighbours.
  const double span_s = n * dt;
  const int k_lo = std::max(1, static_cast<int>(std::ceil(min_hz * span_s))), k_hi = std::min<int>(n / 2, std::floor(max_hz * span_s));
  if (k_hi < k_lo) return fit;
  std::vector<double> power(k_hi + 2, 0);
  for (const std::vector<double>& y : signals) {
    const double mean = std::accumulate(y.begin(), y.end(), 0.0) / n;
    for (int k = std::max(1, k_lo - 1); k <= std::min<int>(k_hi + 1, n / 2); ++k) {
      std::complex<double> c = 0;
      for (size_t i = 0; i < n; ++i) c += (y[i] - mean) * std::polar(1.0, -kTau * k * i / n);
      power[k] += std::norm(c);
    }
  }
  // The lowest strong peak, not the strongest: at high duty factors (a hexapod's wave) the second
  // harmonic of a contact signal is nearly as strong as the stride itself.
  int strongest = k_lo;
  for (int k = k_lo; k <= k_hi; ++k) strongest = power[k] > power[strongest] ? k : strongest;
  int peak = strongest;
  for (int k = k_lo; k < strongest; ++k) {
    if (power[k] >= 0.4 * power[strongest] && power[k] >= power[k - 1] && power[k] >= power[k + 1]) {
      peak = k;
      break;
    }
  }
  double shift = 0;
  const double curve = power[peak - 1] - 2 * power[peak] + power[peak + 1];
  if (peak > 1 && curve < 0) shift = std::clamp(0.5 * (power[peak - 1] - power[peak + 1]) / curve, -0.5, 0.5);
  double f = (peak + shift) / span_s;
  // Every foot's sinusoid at that frequency, then all of them and the frequency together.
  std::vector<std::array<double, 3>> foot(feet);
  ceres::Problem problem;
  for (size_t k = 0; k < feet; ++k) {
    linear_fit(signals[k], dt, f, foot[k][0], foot[k][1], foot[k][2]);
    problem.AddResidualBlock(new SinusoidResidual(&signals[k], dt), nullptr, &f, foot[k].data());
  }
  problem.SetParameterLowerBound(&f, 0, min_hz);
  problem.SetParameterUpperBound(&f, 0, max_hz);
  ceres::Solver::Options options;
  options.max_num_iterations = 30;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  fit.frequency_hz = f;
  double residual = 0, total = 0;
  for (size_t k = 0; k < feet; ++k) {
    double a = foot[k][0], phase = foot[k][1];
    if (a < 0) a = -a, phase += 0.5;
    fit.amplitude.push_back(a);
    fit.phase_cycles.push_back(wrap01(phase));
    fit.offset.push_back(foot[k][2]);
    const double mean = std::accumulate(signals[k].begin(), signals[k].end(), 0.0) / n;
    for (size_t i = 0; i < n; ++i) {
      const double e = a * std::sin(kTau * (f * i * dt + phase)) + foot[k][2] - signals[k][i];
      residual += e * e;
      total += (signals[k][i] - mean) * (signals[k][i] - mean);
    }
  }
  fit.r2 = total > 0 ? 1 - residual / total : 0;
  return fit;
}

GaitPhase analyse_phase(const std::vector<uint8_t>& contact, int feet, double dt, const std::vector<FootPlace>& places) {
  GaitPhase g;
  const int frames = feet > 0 ? static_cast<int>(contact.size() / feet) : 0;
  if (frames < 8 || feet < 1) return g;
  // Windows of 4 s (a few strides at any speed), half overlapping: a clip may change speed.
  const int width = std::min(frames, static_cast<int>(std::lround(4.0 / dt)));
  const int hop = std::max(1, width / 2);
  std::vector<double> hz;
  std::vector<std::vector<double>> events(feet);
  for (int start = 0; start + width <= frames; start += hop) {
    ++g.windows;
    std::vector<std::vector<double>> signals(feet, std::vector<double>(width));
    bool all_step = true;
    for (int k = 0; k < feet; ++k) {
      double down = 0;
      for (int i = 0; i < width; ++i) down += signals[k][i] = contact[static_cast<size_t>(start + i) * feet + k];
      all_step = all_step && down > 0.05 * width && down < 0.98 * width;
    }
    if (!all_step) continue;
    const SinusoidFit fit = fit_sinusoids(signals, dt, std::max(0.4, 1.5 / (width * dt)));
    // A window too short for the band (under 0.3 s) has no fit: nothing to index.
    if (fit.amplitude.size() != static_cast<size_t>(feet)) continue;
    // A square wave of duty β keeps 2·sin²(πβ)/(π²·β(1−β)) of its variance in the fundamental, at
    // amplitude (2/π)·sin(πβ): the fit holds when it gets half of what the duties allow.
    double ideal_r2 = 0;
    bool holds = true;
    for (int k = 0; k < feet; ++k) {
      const double duty = std::accumulate(signals[k].begin(), signals[k].end(), 0.0) / width, s = std::sin(M_PI * duty);
      ideal_r2 += 2 * s * s / (M_PI * M_PI * duty * (1 - duty)) / feet;
      holds = holds && fit.amplitude[k] > 0.5 * (2 / M_PI) * s;
    }
    holds = holds && fit.r2 > 0.5 * ideal_r2;
    if (!holds) continue;
    ++g.fitted_windows;
    hz.push_back(fit.frequency_hz);
    g.fit_r2 += fit.r2;
    // Mid-stance is the sinusoid's peak, where f·t + φ = 1/4.
    std::vector<double> rel(feet);
    for (int k = 0; k < feet; ++k) rel[k] = wrap01((0.25 - fit.phase_cycles[k]) - (0.25 - fit.phase_cycles[0]));
    for (int k = 0; k < feet; ++k) events[k].push_back(rel[k]);
    g.window_relative_cycles.push_back(rel);
  }
  if (g.fitted_windows == 0) return g;
  g.valid = true;
  g.fit_r2 /= g.fitted_windows;
  std::nth_element(hz.begin(), hz.begin() + hz.size() / 2, hz.end());
  g.frequency_hz = hz[hz.size() / 2];
  for (int k = 0; k < feet; ++k) g.relative_cycles.push_back(circular_mean_cycles(events[k]));
  g.distance_cycles = 0;
  for (const GaitPattern& p : canonical_patterns(places)) {
    const double d = phase_distance_cycles(g.relative_cycles, p.touchdown_cycles);
    if (g.nearest_gait.empty() || d < g.distance_cycles) g.nearest_gait = p.name, g.distance_cycles = d;
  }
  return g;
}

std::vector<GaitPattern> canonical_patterns(const std::vector<FootPlace>& places) {
  int per_side[2] = {0, 0};
  for (const FootPlace& p : places) {
    if (p.side < 0) return {};
    ++per_side[p.side];
  }
  const int n = per_side[0];
  if (n == 0 || per_side[1] != n) return {};
  auto pattern = [&](const std::string& name, auto phase_of) {
    GaitPattern g{name, {}};
    for (const FootPlace& p : places) g.touchdown_cycles.push_back(wrap01(phase_of(p.rank_from_front, p.side)));
    return g;
  };
  std::vector<GaitPattern> out;
  // Left and right alternate in every row, neighbours in a row alternate: walk and run, trot, tripod.
  const char* alternating = n == 1 ? "walk or run" : n == 2 ? "trot" : n == 3 ? "tripod" : "alternating tetrapod";
  out.push_back(pattern(alternating, [](int r, int s) { return 0.5 * ((r + s) % 2); }));
  out.push_back(pattern(n == 1 ? "hop" : "pronk", [](int, int) { return 0.0; }));
  if (n == 1) return out;
  // A wave running forward along each side, the sides half a cycle apart.
  out.push_back(pattern(n == 2 ? "lateral-sequence walk" : "wave", [n](int r, int s) { return 0.5 * s + (n - 1 - r) / (2.0 * n); }));
  out.push_back(pattern("pace", [](int, int s) { return 0.5 * s; }));
  if (n != 2) return out;
  out.push_back(pattern("diagonal-sequence walk", [](int r, int s) { return 0.5 * s - (1 - r) / 4.0; }));
  out.push_back(pattern("bound", [](int r, int) { return 0.5 * (1 - r); }));
  for (int lead = 0; lead < 2; ++lead) {  // each with either side leading
    const std::string side = lead ? " (right lead)" : " (left lead)";
    auto led = [lead](int s) { return lead ? 1 - s : s; };
    out.push_back(pattern("canter" + side, [&](int r, int s) { return r == 1 ? 0.3 * led(s) : 0.3 + 0.3 * led(s); }));
    out.push_back(pattern("rotary gallop" + side, [&](int r, int s) { return r == 1 ? 0.1 * led(s) : 0.6 - 0.1 * led(s); }));
    out.push_back(pattern("transverse gallop" + side, [&](int r, int s) { return r == 1 ? 0.1 * led(s) : 0.5 + 0.1 * led(s); }));
  }
  return out;
}

double best_shift_cycles(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(std::min(a.size(), b.size()));
  for (size_t k = 0; k < d.size(); ++k) d[k] = a[k] - b[k];
  return circular_mean_cycles(d);
}

double phase_distance_cycles(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || a.size() != b.size()) return 0;
  const double shift = best_shift_cycles(a, b);
  double sum = 0;
  for (size_t k = 0; k < a.size(); ++k) sum += wrap_half(a[k] - b[k] - shift) * wrap_half(a[k] - b[k] - shift);
  return std::sqrt(sum / a.size());
}

std::optional<double> contact_correlation(const std::vector<uint8_t>& tc, const std::vector<FootPlace>& tp, double tdt, double thz,
                                          const std::vector<uint8_t>& sc, const std::vector<FootPlace>& sp, double sdt, double shz) {
  if (thz <= 0 || shz <= 0 || tp.empty() || sp.empty()) return std::nullopt;
  const int tn = static_cast<int>(tc.size() / tp.size()), sn = static_cast<int>(sc.size() / sp.size());
  const int cycles = static_cast<int>(std::floor(std::min(tn * tdt * thz, sn * sdt * shz)));
  if (cycles < 1) return std::nullopt;
  constexpr int kPerCycle = 32;
  const int samples = cycles * kPerCycle;
  // Each signal on its own stride cycles: sample j is cycle j / kPerCycle.
  auto resample = [&](const std::vector<uint8_t>& c, int feet, int frames, double dt, double hz, int foot) {
    std::vector<double> out(samples);
    for (int j = 0; j < samples; ++j) {
      const int frame = std::min(frames - 1, static_cast<int>(std::lround(j / (kPerCycle * hz * dt))));
      out[j] = c[static_cast<size_t>(frame) * feet + foot];
    }
    const double mean = std::accumulate(out.begin(), out.end(), 0.0) / samples;
    double norm = 0;
    for (double& v : out) v -= mean, norm += v * v;
    if (norm < 1e-9) return std::vector<double>{};
    for (double& v : out) v /= std::sqrt(norm);
    return out;
  };
  std::vector<std::pair<std::vector<double>, std::vector<double>>> pairs;
  for (size_t t = 0; t < tp.size(); ++t) {
    for (size_t s = 0; s < sp.size(); ++s) {
      if (tp[t].side < 0 || tp[t].side != sp[s].side || tp[t].rank_from_back != sp[s].rank_from_back) continue;
      auto a = resample(tc, static_cast<int>(tp.size()), tn, tdt, thz, static_cast<int>(t));
      auto b = resample(sc, static_cast<int>(sp.size()), sn, sdt, shz, static_cast<int>(s));
      if (!a.empty() && !b.empty()) pairs.emplace_back(std::move(a), std::move(b));
    }
  }
  if (pairs.empty()) return std::nullopt;
  // One lag for all pairs keeps the timing between limbs; circular over whole cycles.
  double best = -1;
  for (int lag = 0; lag < kPerCycle; ++lag) {
    double mean = 0;
    for (const auto& [a, b] : pairs) {
      double dot = 0;
      for (int j = 0; j < samples; ++j) dot += a[j] * b[(j + lag) % samples];
      mean += dot / pairs.size();
    }
    best = std::max(best, mean);
  }
  return best;
}

}  // namespace puppetry::metrics
