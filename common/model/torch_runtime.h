#pragma once
// Process-wide LibTorch settings every binary that runs a model applies once
// at start-up.

namespace gp {

// Sets LibTorch's intra-op threads (one was faster than two on these 2-core
// machines, DESIGN.md) and raises glibc's mmap threshold to 32 MB (and the trim threshold to 256 MB): LibTorch
// frees and reallocates its activation buffers every forward pass, and with
// the default threshold each of them became a fresh mmap/munmap pair with
// page faults, measured to slow small-batch inference several times.
void configure_torch_runtime(int threads = 1);

}  // namespace gp
