#include "learner/blas_threads.h"

#include <dlfcn.h>

namespace gp {

bool limit_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  // Looked up at run time: the BLAS is whatever libblas.so.3 resolves to.
  void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (!symbol) return false;
  reinterpret_cast<SetThreads>(symbol)(threads);
  return true;
}

}  // namespace gp
