// Patch matching, the machinery of synth/genmm.h (GenMM): a motion as a [frame, channel] matrix,
// its patches, their distances under bidirectional similarity, matches (nearest, or coherent: runs
// of exemplar patches in step), the principal axes patches are compared in, and the two ways back
// from matches to frames (the vote, copied runs).
#pragma once
#include <Eigen/Dense>

#include <utility>
#include <vector>

namespace puppetry::synth {

using Features = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // [frame, channel]

// `x` at `frames` frames by linear interpolation over the same span of time.
Features resample(const Features& x, int frames);

// Patches of `p` frames, flattened, one per row: every start of each clip (never across clips), or
// with `wrap` every start of a looping sequence; `origin` gets each row's (clip, start).
Features patches(const std::vector<Features>& clips, int p, bool wrap, std::vector<std::pair<int, int>>* origin = nullptr);

// [query, key] squared distances, each key's column normalised by its best distance to any query
// plus `alpha` (bidirectional similarity); an infinite `alpha`: plain distances. The same sums
// whatever `threads`.
Eigen::MatrixXf patch_distances(const Features& queries, const Features& keys, float alpha, int threads);

// For each query (row of `d`), the key of least distance.
std::vector<int> nearest_of(const Eigen::MatrixXf& d);

// For each query, a key on the path of least summed distance where a run goes on in step (key + 1
// of the same clip, `key_origin`) or holds a `still` key for free, and a seam costs `seam_cost`
// median nearest distances; with `wrap` the path also runs from its last query into its first.
std::vector<int> coherent_keys(const Eigen::MatrixXf& d, const std::vector<std::pair<int, int>>& key_origin, const std::vector<char>& still,
                               double seam_cost, bool wrap);

// Keys whose patch barely differs from the next one's in the same clip: a still pose.
std::vector<char> still_keys(const Features& keys, const std::vector<std::pair<int, int>>& key_origin);

// The first `dims` principal directions of patch rows (D × dims, orthonormal) and their mean.
struct Basis {
  Eigen::RowVectorXf mean;
  Features axes;  // D × dims
};
Basis principal_axes(const Features& keys, int dims);

// Every patch of `clips` (as patches() lays them out) in the basis, without building the patches.
Features project_patches(const std::vector<Features>& clips, int p, bool wrap, const Basis& basis, int threads);

// Each of `frames` frames (of `channels`) the mean of the matched key patches `nn` over it.
Features vote(const Features& keys, const std::vector<int>& nn, int frames, int p, int channels, bool wrap);

// The frames `source` ([frame]: clip, frame of `clips`) points at, copied run by run (a run: frames
// a frame on, or held) and cross-faded `ramp` frames either side of each seam.
Features copy_runs(const std::vector<Features>& clips, const std::vector<std::pair<int, int>>& source, int ramp, bool wrap);

}  // namespace puppetry::synth
