// Causal retargeting of a stream, frame by frame, through the networks: the source's frames are
// paced to the target (equal Froude number) at the models' rate; every latent step (8 frames) the
// last window goes through encoder, transfer and decoder, and the frames it settles come out,
// cross-faded with the previous window's, the root travelling as the source does, each foot held
// from touchdown while its recent frames label it down. Output lags input by a fixed latency.
#pragma once
#include <deque>
#include <vector>

#include "retarget/neural_retarget.h"

namespace puppetry::retarget {

class StreamRetargeter {
 public:
  // `source_skeleton` must be the source autoencoder's (names and parents); canonical frames.
  StreamRetargeter(const NeuralModels& models, const motion::Skeleton& source_skeleton, double source_frame_time_s,
                   const transfer::RetargetOptions& options);
  // One source frame (a 1-frame motion on the source skeleton) in; the target frames now due out.
  std::vector<motion::Motion> push(const motion::Motion& frame);
  // At the end of the input: the frames still due (the last frame held while the windows finish).
  std::vector<motion::Motion> flush();
  // Output frames between a source frame's time (paced) and its target frame's leaving, at most.
  int latency_frames() const { return hop_ + lookahead_ - 1; }
  double frame_time_s() const { return 1.0 / models_.target.spec.fps; }

 private:
  void add_paced(motion::Motion frame, std::vector<motion::Motion>& out);
  void run_window(std::vector<motion::Motion>& out);
  motion::Motion emit(const torch::Tensor& column);

  const NeuralModels& models_;
  transfer::RetargetOptions options_;
  transfer::Body species_, target_;
  double source_dt_ = 0, pace_ = 1, scale_ = 1;
  int window_ = 64, hop_ = 8, lookahead_ = 8;
  long long inputs_ = 0, paced_ = 0, emitted_ = 0;  // source frames in, paced frames made, target frames out
  motion::Motion previous_input_;
  std::deque<motion::Motion> buffer_;  // the last window's paced frames (1-frame motions)
  torch::Tensor settled_;              // the previous window's decode of the frames the next one emits
  torch::Tensor target_bones_;         // the target's rest offsets, normalised: the decoder's static input
  bool started_ = false;
  motion::Vec3 at_ = motion::Vec3::Zero();
  double yaw_rad_ = 0;
  double offset_rad_ = 0;              // the target's heading frame against the source's
  std::deque<motion::Motion> recent_;  // the last second of output, for contact labels
  std::vector<int> down_since_;        // per foot: frames since touchdown (-1: up)
  std::vector<motion::Vec3> held_;     // per foot: where it touched down
};

}  // namespace puppetry::retarget
