#pragma once
// LibTorch from Debian calls the system BLAS; with OpenBLAS (pthread build)
// that BLAS runs its own thread pool, which torch::set_num_threads() does not
// reach. On these shared 2-core machines its spinning threads made a PPO
// epoch on the 40x40 warehouse about 20x slower (68 s against 3.3 s,
// ppo_trainer_test DISABLED_Bench). Call this once at start-up, beside
// torch::set_num_threads().

namespace gp {

// Sets OpenBLAS's thread count when OpenBLAS is the loaded BLAS; false when
// it is not (nothing to do then).
bool limit_blas_threads(int threads);

}  // namespace gp
