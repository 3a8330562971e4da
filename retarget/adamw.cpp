#include "retarget/adamw.h"

#include <torch/csrc/autograd/variable.h>

#include <cmath>

#include "motion/error.h"

namespace puppetry::retarget {

AdamW::AdamW(const torch::OrderedDict<std::string, torch::Tensor>& params, AdamWOptions options) : options_(options) {
  for (const auto& p : params) {
    if (p.value().scalar_type() != torch::kFloat || !p.value().is_contiguous())
      throw motion::Error("AdamW: parameter '" + p.key() + "' is not a contiguous float tensor");
    names_.push_back(p.key());
    params_.push_back(p.value());
    m_.push_back(torch::zeros_like(p.value()));
    v_.push_back(torch::zeros_like(p.value()));
  }
}

void AdamW::zero_grad() {
  for (auto& p : params_)
    if (p.grad().defined()) p.grad().zero_();
}

void AdamW::step(double learning_rate, double weight_decay) {
  torch::NoGradGuard no_grad;
  ++steps_;
  const double b1 = options_.beta1, b2 = options_.beta2, t = static_cast<double>(steps_);
  const float decay = static_cast<float>(1 - learning_rate * weight_decay), fb1 = static_cast<float>(b1),
              fb2 = static_cast<float>(b2), eps = static_cast<float>(options_.epsilon);
  const float step_size = static_cast<float>(learning_rate / (1 - std::pow(b1, t)));
  const float root_c2 = static_cast<float>(1 / std::sqrt(1 - std::pow(b2, t)));  // sqrt(v / c2) = sqrt(v) · root_c2
  for (size_t i = 0; i < params_.size(); ++i) {
    const torch::Tensor g = params_[i].grad().defined() ? params_[i].grad().contiguous() : torch::Tensor();
    if (!g.defined()) continue;
    float *p = params_[i].data_ptr<float>(), *m = m_[i].data_ptr<float>(), *v = v_[i].data_ptr<float>();
    const float* gp = g.data_ptr<float>();
    at::parallel_for(0, params_[i].numel(), 1 << 14, [&](int64_t begin, int64_t end) {
      for (int64_t k = begin; k < end; ++k) {
        m[k] = fb1 * m[k] + (1 - fb1) * gp[k];
        v[k] = fb2 * v[k] + (1 - fb2) * gp[k] * gp[k];
        p[k] = p[k] * decay - step_size * m[k] / (std::sqrt(v[k]) * root_c2 + eps);
      }
    });
    // Written through raw pointers, which libtorch does not see: caches keyed on a parameter's
    // version (SkeletalConv's prepacked weights) must learn that it changed.
    torch::autograd::impl::bump_version(params_[i]);
  }
}

void AdamW::save(std::map<std::string, torch::Tensor>& tensors) const {
  for (size_t i = 0; i < names_.size(); ++i) tensors["adam.m." + names_[i]] = m_[i], tensors["adam.v." + names_[i]] = v_[i];
}

void AdamW::load(const std::map<std::string, torch::Tensor>& tensors, long long steps) {
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < names_.size(); ++i) {
    m_[i].copy_(tensors.at("adam.m." + names_[i]));
    v_[i].copy_(tensors.at("adam.v." + names_[i]));
  }
  steps_ = steps;
}

}  // namespace puppetry::retarget
