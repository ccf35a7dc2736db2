#pragma once
// The zip archives policy files are (torch::pickle_save's format), written
// and read with two changes from LibTorch's own functions:
//  - written without type tags: LibTorch's pickler writes a typed dict
//    (c10::Dict<std::string, torch::Tensor> and the like) with a call of
//    torch.jit._pickle.restore_type_tag, which torch.load(weights_only=True),
//    the default from PyTorch 2.6, refuses. Without them the archive holds
//    only dicts, strings, numbers and tensors, which every torch.load
//    accepts; reading gives the same values (dicts of IValues).
//  - read with the size of every tensor record: torch::pickle_load gives a
//    storage the byte count the pickle declares, whatever the zip record
//    holds, so a record cut short gave tensors that read past their buffer.

#include <torch/torch.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace gp {

// The same zip archive as torch::pickle_save(value), minus the type tags.
std::vector<char> pickle_save_untagged(const c10::IValue& value);

// What torch::pickle_load(bytes) returns, plus the byte count of the record
// behind every storage, by the storage's data pointer. Throws c10::Error for
// an archive LibTorch cannot read.
struct LoadedArchive {
  c10::IValue value;
  std::map<const void*, size_t> record_bytes;
};
LoadedArchive pickle_load_sized(const std::string& bytes);

}  // namespace gp
