#include "model/torch_runtime.h"

#include <malloc.h>
#include <torch/torch.h>

namespace gp {

void configure_torch_runtime(int threads) {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  torch::set_num_threads(threads);
}

}  // namespace gp
