#pragma once
// A walk over a pickle's opcodes before LibTorch's unpickler reads them.
// That unpickler allocates whatever a damaged pickle declares: the length of
// a string or bytes opcode (malloc(4278190083), found by
// fuzz/fuzz_policy_file) and room for a memo index (LONG_BINPUT reserves
// 2 x index entries). This check refuses any length past the end of the data
// and any memo index beyond the number of opcodes, so nothing is allocated
// that the data cannot back. Opcodes and their argument layouts are those of
// Python's pickletools (protocols 0 to 5).

#include <cstddef>
#include <stdexcept>

namespace gp {

struct PickleError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws PickleError naming the opcode and its offset.
void check_pickle(const char* data, size_t size);

}  // namespace gp
