// How many CPU threads the networks use.
#pragma once

namespace puppetry::retarget {

// libtorch's own threads (0: one per core). OpenBLAS, which libtorch calls for its few matrix
// products, is held to one thread: its pool spun against libtorch's on two cores, and those small
// products took about 80 ms of a CMU training step at batch 64 (the step: 0.46–0.57 s with its
// threads, 0.34–0.43 s without). A BLAS other than OpenBLAS is left as it is.
void set_cpu_threads(int threads);

}  // namespace puppetry::retarget
