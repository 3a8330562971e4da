#include "retarget/cpu.h"

#include <dlfcn.h>
#include <torch/torch.h>

#include <algorithm>
#include <thread>

namespace puppetry::retarget {

void set_cpu_threads(int threads) {
  torch::set_num_threads(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  using SetThreads = void (*)(int);
  // Looked up, not linked: libtorch may be running on another BLAS.
  if (auto set_blas = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set_blas(1);
}

}  // namespace puppetry::retarget
