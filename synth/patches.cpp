// Patch matching for synth/genmm: patches, their distances, matches (nearest or coherent), the
// principal axes they are compared in, and the two ways back to frames (vote, copied runs).
#include "synth/patches.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

namespace puppetry::synth {

namespace {

// Runs job(0 … blocks − 1) on up to `threads` threads.
template <typename Job>
void run_blocks(int blocks, int threads, const Job& job) {
  const int T = std::max(1, std::min(threads, blocks));
  std::vector<std::thread> pool;
  for (int t = 0; t < T; ++t) {
    pool.emplace_back([&, t]() {
      for (int b = t; b < blocks; b += T) job(b);
    });
  }
  for (std::thread& th : pool) th.join();
}

}  // namespace

// `x` at `frames` frames by linear interpolation over the same span of time.
Features resample(const Features& x, int frames) {
  Features y(frames, x.cols());
  const int F = static_cast<int>(x.rows());
  for (int i = 0; i < frames; ++i) {
    const double t = frames == 1 ? 0 : static_cast<double>(i) * (F - 1) / (frames - 1);
    const int a = std::min(static_cast<int>(t), F - 1), b = std::min(a + 1, F - 1);
    const float w = static_cast<float>(t - a);
    y.row(i) = (1 - w) * x.row(a) + w * x.row(b);
  }
  return y;
}

// Patches of `p` frames, flattened, one per row: every start of each clip (they never cross clips),
// or with `wrap` every start of a looping sequence.
Features patches(const std::vector<Features>& clips, int p, bool wrap, std::vector<std::pair<int, int>>* origin) {
  int rows = 0;
  for (const Features& c : clips) rows += wrap ? static_cast<int>(c.rows()) : static_cast<int>(c.rows()) - p + 1;
  const int C = static_cast<int>(clips[0].cols());
  Features out(rows, static_cast<Eigen::Index>(p) * C);
  int r = 0;
  for (size_t ci = 0; ci < clips.size(); ++ci) {
    const Features& c = clips[ci];
    const int L = static_cast<int>(c.rows()), starts = wrap ? L : L - p + 1;
    for (int s = 0; s < starts; ++s, ++r) {
      for (int k = 0; k < p; ++k) out.block(r, static_cast<Eigen::Index>(k) * C, 1, C) = c.row((s + k) % L);
      if (origin) origin->push_back({static_cast<int>(ci), s});
    }
  }
  return out;
}

// [query, key]: the squared distance of each query row to each key row, normalised by that key's
// best distance to any query (GenMM's bidirectional similarity: a key already matched closely
// costs more to reuse); an infinite `alpha`: the plain distance.
Eigen::MatrixXf patch_distances(const Features& q, const Features& k, float alpha, int threads) {
  const Eigen::Index N = q.rows(), M = k.rows();
  const Eigen::VectorXf qn = q.rowwise().squaredNorm(), kn = k.rowwise().squaredNorm();
  Eigen::MatrixXf d(N, M);  // column-major: a column per key
  // A fixed number of row blocks, whatever the threads: the same products, so the same matches.
  constexpr int kBlocks = 4;
  run_blocks(kBlocks, threads, [&](int t) {
    const Eigen::Index a = N * t / kBlocks, b = N * (t + 1) / kBlocks;
    if (b <= a) return;
    Eigen::MatrixXf block = -2.0f * (q.middleRows(a, b - a) * k.transpose());
    block.colwise() += qn.segment(a, b - a);
    block.rowwise() += kn.transpose();
    d.middleRows(a, b - a) = block.cwiseMax(0.0f);
  });
  if (std::isfinite(alpha)) {
    const Eigen::RowVectorXf least = d.colwise().minCoeff();
    d = d.array().rowwise() * (least.array() + alpha).inverse();
  }
  return d;
}

// For each query (row of `d`), the key of least distance.
std::vector<int> nearest_of(const Eigen::MatrixXf& d) {
  std::vector<int> nn(d.rows());
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    Eigen::Index j = 0;
    d.row(i).minCoeff(&j);
    nn[i] = static_cast<int>(j);
  }
  return nn;
}

// For each query patch (one per output frame start), a key chosen so that the keys run on in
// step (query t + 1 takes key + 1 of the same clip), or stand on a `still` key (one whose patch
// barely differs from the next: a held pose may be held as long as the matches ask), unless a seam
// pays for itself: the path of least summed distances `d` plus `seam_cost` times the median nearest
// distance per seam (Viterbi over every key, the jump to the best previous state in one pass).
// With `wrap` (a loop) the path runs on from its last query into its first: a second pass starts
// from the first pass's first key and pays for the step from its last key back to it.
std::vector<int> coherent_keys(const Eigen::MatrixXf& d, const std::vector<std::pair<int, int>>& key_origin, const std::vector<char>& still,
                               double seam_cost, bool wrap) {
  const Eigen::Index T = d.rows(), M = d.cols();
  Eigen::VectorXf nearest = d.rowwise().minCoeff();
  std::vector<float> sorted(nearest.data(), nearest.data() + T);
  std::nth_element(sorted.begin(), sorted.begin() + T / 2, sorted.end());
  const float seam = static_cast<float>(seam_cost) * std::max(sorted[T / 2], 1e-6f);
  std::vector<char> follows(M, 0);  // key j is key j − 1 a frame on
  for (Eigen::Index j = 1; j < M; ++j)
    follows[j] = key_origin[j].first == key_origin[j - 1].first && key_origin[j].second == key_origin[j - 1].second + 1;
  enum : uint8_t { kJump, kRunOn, kHold };
  std::vector<uint8_t> how(static_cast<size_t>(T * M), kJump);
  std::vector<int> best_before(T, 0);  // at each query, the best state of the query before
  auto pass = [&](int first_key) {
    Eigen::VectorXf acc = d.row(0).transpose(), next(M);
    if (first_key >= 0) {
      acc.setConstant(std::numeric_limits<float>::infinity());
      acc[first_key] = d(0, first_key);
    }
    for (Eigen::Index t = 1; t < T; ++t) {
      Eigen::Index b = 0;
      const float jump = acc.minCoeff(&b) + seam;
      best_before[t] = static_cast<int>(b);
      for (Eigen::Index j = 0; j < M; ++j) {
        float from = jump;
        uint8_t way = kJump;
        if (follows[j] && acc[j - 1] <= from) from = acc[j - 1], way = kRunOn;
        if (still[j] && acc[j] < from) from = acc[j], way = kHold;
        how[static_cast<size_t>(t * M + j)] = way;
        next[j] = d(t, j) + from;
      }
      std::swap(acc, next);
    }
    if (first_key >= 0) {  // what the step back round to the first key costs
      for (Eigen::Index j = 0; j < M; ++j) {
        const bool in_step = (j + 1 == first_key && follows[first_key]) || (j == first_key && still[j]);
        acc[j] += in_step ? 0.0f : seam;
      }
    }
    std::vector<int> keys(T);
    Eigen::Index j = 0;
    acc.minCoeff(&j);
    for (Eigen::Index t = T - 1; t >= 0; --t) {
      keys[t] = static_cast<int>(j);
      if (t == 0) break;
      const uint8_t way = how[static_cast<size_t>(t * M + j)];
      j = way == kRunOn ? j - 1 : way == kHold ? j : best_before[t];
    }
    return keys;
  };
  const std::vector<int> keys = pass(-1);
  return wrap ? pass(keys[0]) : keys;
}

// Keys whose patch barely differs from the next one's (the same clip a frame on): under a
// hundredth of the median such step. A still pose, which a copied run may hold.
std::vector<char> still_keys(const Features& keys, const std::vector<std::pair<int, int>>& key_origin) {
  const Eigen::Index M = keys.rows();
  std::vector<float> step(M, -1);
  for (Eigen::Index j = 0; j + 1 < M; ++j)
    if (key_origin[j + 1].first == key_origin[j].first) step[j] = (keys.row(j + 1) - keys.row(j)).squaredNorm();
  std::vector<float> steps;
  for (float v : step)
    if (v >= 0) steps.push_back(v);
  std::vector<char> still(M, 0);
  if (steps.empty()) return still;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const float median = steps[steps.size() / 2];
  for (Eigen::Index j = 0; j < M; ++j) still[j] = step[j] >= 0 && step[j] < 0.01f * median;
  return still;
}

Basis principal_axes(const Features& keys, int dims) {
  // A randomised range finder with one power iteration (Halko et al. 2011): two passes over the
  // keys instead of an eigensolver over them; the same seed every time, so the same axes.
  Basis b;
  b.mean = keys.colwise().mean();
  const Eigen::MatrixXf centred = keys.rowwise() - b.mean;
  const Eigen::Index D = keys.cols(), l = std::min<Eigen::Index>(dims + 8, std::min(D, keys.rows()));
  std::mt19937 rng(12345);
  std::normal_distribution<float> normal;
  Eigen::MatrixXf omega(D, l);
  for (Eigen::Index i = 0; i < omega.size(); ++i) omega.data()[i] = normal(rng);
  Eigen::MatrixXf y = centred.transpose() * (centred * omega);
  y = Eigen::HouseholderQR<Eigen::MatrixXf>(y).householderQ() * Eigen::MatrixXf::Identity(D, l);
  y = centred.transpose() * (centred * y);
  const Eigen::MatrixXf q = Eigen::HouseholderQR<Eigen::MatrixXf>(y).householderQ() * Eigen::MatrixXf::Identity(D, l);
  Eigen::JacobiSVD<Eigen::MatrixXf> svd(centred * q, Eigen::ComputeThinV);
  b.axes = q * svd.matrixV().leftCols(std::min<Eigen::Index>(dims, l));
  return b;
}

// Every patch of `clips` (as patches() lays them out) in the basis, without building the patches:
// a patch's projection is the sum over its frames k of frame(s + k) times the axes' rows for k.
Features project_patches(const std::vector<Features>& clips, int p, bool wrap, const Basis& b, int threads) {
  const Eigen::Index C = clips[0].cols(), dims = b.axes.cols();
  int rows = 0;
  for (const Features& c : clips) rows += wrap ? static_cast<int>(c.rows()) : static_cast<int>(c.rows()) - p + 1;
  // The patch's frames in two shares, each summed on its own (a thread each), then added: the
  // same sums whatever the threads.
  constexpr int T = 2;
  std::vector<Features> share(T, Features::Zero(rows, dims));
  run_blocks(T, threads, [&](int t) {
    Features part;
    for (int k = t; k < p; k += T) {
      Eigen::Index r = 0;
      for (const Features& c : clips) {
        const Eigen::Index L = c.rows(), starts = wrap ? L : L - p + 1;
        part.noalias() = c * b.axes.middleRows(static_cast<Eigen::Index>(k) * C, C);  // L × dims
        for (Eigen::Index s = 0; s < starts; ++s) share[t].row(r + s) += part.row((s + k) % L);
        r += starts;
      }
    }
  });
  share[0] += share[1];
  share[0].rowwise() -= b.mean * b.axes;
  return share[0];
}

// Each frame the mean of the matched patches over it.
Features vote(const Features& keys, const std::vector<int>& nn, int frames, int p, int C, bool wrap) {
  Features out = Features::Zero(frames, C);
  Eigen::VectorXf count = Eigen::VectorXf::Zero(frames);
  for (size_t i = 0; i < nn.size(); ++i) {
    for (int k = 0; k < p; ++k) {
      const int t = wrap ? static_cast<int>((i + k) % frames) : static_cast<int>(i) + k;
      out.row(t) += keys.block(nn[i], static_cast<Eigen::Index>(k) * C, 1, C);
      count[t] += 1;
    }
  }
  for (int t = 0; t < frames; ++t) out.row(t) /= std::max(1.0f, count[t]);
  return out;
}

// The output as the exemplar runs `source` ([frame]: clip, frame) points at, each run copied whole
// and run on `ramp` frames past its ends, cross-faded there with its neighbours (weights that sum
// to one): within a run the legs, the root's path and the contacts are one exemplar's, so a
// planted foot stays put, where a mean of patches from different steps slides.
Features copy_runs(const std::vector<Features>& ex, const std::vector<std::pair<int, int>>& source, int ramp, bool wrap) {
  const int F = static_cast<int>(source.size());
  auto follows = [&](int t) {  // frame t continues frame t − 1's run (a frame on, or held)
    const int u = wrap ? (t + F - 1) % F : t - 1;
    return u >= 0 && source[t].first == source[u].first && (source[t].second == source[u].second + 1 || source[t].second == source[u].second);
  };
  std::vector<int> starts;  // with `wrap`, the last run runs on round the end into the first
  for (int t = 0; t < F; ++t)
    if (!follows(t)) starts.push_back(t);
  if (starts.empty()) starts.push_back(0);  // one run round a loop: cross-faded with itself at 0
  auto rise = [](double x) { x = std::clamp(x, 0.0, 1.0); return x * x * (3 - 2 * x); };
  Features out = Features::Zero(F, ex[0].cols());
  Eigen::VectorXf weight_sum = Eigen::VectorXf::Zero(F);
  const int runs = static_cast<int>(starts.size());
  for (int r = 0; r < runs; ++r) {
    const int a = starts[r], b = r + 1 < runs ? starts[r + 1] : (wrap ? starts[0] + F : F);  // [a, b)
    const int clip = source[a].first, L = static_cast<int>(ex[clip].rows());
    // Inside the run its own frames; past its ends, run on from them.
    auto frame_at = [&](int u) {
      const int f = u < a ? source[a].second + (u - a) : u >= b ? source[(b - 1) % F].second + (u - b + 1) : source[u % F].second;
      return std::clamp(f, 0, L - 1);
    };
    const bool fade_in = wrap || a > 0, fade_out = wrap || b < F;
    for (int u = a - (fade_in ? ramp : 0); u < b + (fade_out ? ramp : 0); ++u) {
      // A smooth step up over the ramp frames either side of the seam before a, down over b's.
      const double w = (fade_in ? rise((u - a + ramp + 0.5) / (2.0 * ramp)) : 1.0) *
                       (fade_out ? 1.0 - rise((u - b + ramp + 0.5) / (2.0 * ramp)) : 1.0);
      const int t = wrap ? ((u % F) + F) % F : u;
      if (w <= 0 || t < 0 || t >= F) continue;
      out.row(t) += static_cast<float>(w) * ex[clip].row(frame_at(u));
      weight_sum[t] += static_cast<float>(w);
    }
  }
  for (int t = 0; t < F; ++t) out.row(t) /= std::max(1e-6f, weight_sum[t]);
  return out;
}

}  // namespace puppetry::synth
