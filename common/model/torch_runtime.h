#pragma once
// Process-wide LibTorch settings every binary that runs a model applies once
// at start-up (tests too, for representative speed).

namespace gp {

// Sets LibTorch's intra-op threads and the BLAS's own thread pool to
// `threads` (one was faster than two on these 2-core machines; docs/design.md,
// "Measured facts the code relies on"),
// raises glibc's mmap threshold to 32 MB and trim threshold to 256 MB, and
// turns mmap allocations off (M_MMAP_MAX 0).
//  - BLAS: LibTorch from Debian calls the system BLAS; OpenBLAS (pthread
//    build) runs its own pool, which torch::set_num_threads() does not reach;
//    its spinning threads made a PPO epoch about 20x slower (68 s against
//    3.3 s, ppo_trainer_test DISABLED_Bench).
//  - malloc: LibTorch frees and reallocates its activation buffers every
//    forward pass; with glibc's defaults each became a fresh mmap/munmap pair
//    with page faults, which made rollout about 12x slower. 32 MB is glibc's
//    ceiling for the threshold and a PPO minibatch's activations are larger,
//    so mmap is turned off altogether: a 40x40/30 update was 7x slower.
void configure_torch_runtime(int threads = 1);

// OpenBLAS's thread count when OpenBLAS is the loaded BLAS; false when it is
// not (nothing to do then).
bool limit_blas_threads(int threads);

}  // namespace gp
