#include "model/torch_runtime.h"

#include <dlfcn.h>
#include <malloc.h>
#include <torch/torch.h>

namespace gp {

bool limit_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  // Looked up at run time: the BLAS is whatever libblas.so.3 resolves to.
  void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (!symbol) return false;
  reinterpret_cast<SetThreads>(symbol)(threads);
  return true;
}

void configure_torch_runtime(int threads) {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // 32 MB is glibc's ceiling for the threshold; a PPO minibatch's activations
  // are larger, so without this they would still be fresh mmaps each pass.
  mallopt(M_MMAP_MAX, 0);
  torch::set_num_threads(threads);
  limit_blas_threads(threads);
}

}  // namespace gp
