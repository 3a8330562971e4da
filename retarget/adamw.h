// AdamW (decoupled weight decay) over a module's parameters, with state a checkpoint can carry.
// Own rather than torch::optim's so a resumed run continues the same moments, and fused: one pass
// per parameter instead of seven (torch's took 100 ms of a 0.55 s CMU step at batch 64).
#pragma once
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

namespace puppetry::retarget {

struct AdamWOptions {
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;
};

class AdamW {
 public:
  explicit AdamW(const torch::OrderedDict<std::string, torch::Tensor>& params, AdamWOptions options = {});
  void zero_grad();
  // One update of every parameter with a gradient: decay by lr × weight_decay, then the Adam step.
  void step(double learning_rate, double weight_decay);
  // The moments as named tensors ("adam.m.NAME", "adam.v.NAME"), and back.
  void save(std::map<std::string, torch::Tensor>& tensors) const;
  void load(const std::map<std::string, torch::Tensor>& tensors, long long steps);
  long long steps() const { return steps_; }

 private:
  AdamWOptions options_;
  std::vector<std::string> names_;
  std::vector<torch::Tensor> params_, m_, v_;
  long long steps_ = 0;
};

}  // namespace puppetry::retarget
