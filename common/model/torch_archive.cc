#include "model/torch_archive.h"

#include "model/pickle_scan.h"

#include <caffe2/serialize/inline_container.h>
#include <torch/csrc/jit/serialization/export.h>
#include <torch/csrc/jit/serialization/pickler.h>
#include <torch/csrc/jit/serialization/unpickler.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <tuple>

namespace gp {

// What torch::jit::pickle_save does (LibTorch 1.13,
// torch/csrc/jit/serialization/pickle.cpp), with tag_aggregates false.
std::vector<char> pickle_save_untagged(const c10::IValue& value) {
  std::vector<char> pickle_data;
  torch::jit::Pickler pickler(
      [&](const char* buf, size_t size) { pickle_data.insert(pickle_data.end(), buf, buf + size); },
      /*tensor_table=*/nullptr, /*type_renamer=*/nullptr, /*memoized_class_types=*/nullptr,
      /*get_tensor_id=*/nullptr, /*tag_aggregates=*/false);
  pickler.protocol();
  pickler.pushIValue(value);
  pickler.stop();

  std::vector<char> container;
  container.reserve(pickle_data.size());
  caffe2::serialize::PyTorchStreamWriter writer([&](const void* bytes, size_t len) {
    const char* b = static_cast<const char*>(bytes);
    container.insert(container.end(), b, b + len);
    return len;
  });
  torch::jit::writeArchiveAndTensors("data", pickle_data.data(), pickle_data.size(),
                                     pickler.tensorData(), writer);
  writer.writeEndOfFile();
  return container;
}

// What torch::jit::pickle_load does (readArchiveAndTensors in
// torch/csrc/jit/serialization/import_read.cpp), noting each record's size.
LoadedArchive pickle_load_sized(const std::string& bytes) {
  std::istringstream stream(bytes);
  caffe2::serialize::PyTorchStreamReader reader(&stream);
  at::DataPtr pickle;
  size_t pickle_size = 0;
  std::tie(pickle, pickle_size) = reader.getRecord("data.pkl");
  const char* data = static_cast<const char*>(pickle.get());
  check_pickle(data, pickle_size);  // before LibTorch allocates what it declares
  size_t read = 0;
  LoadedArchive out;
  torch::jit::Unpickler unpickler(
      [&](char* buffer, size_t len) -> size_t {
        len = std::min(pickle_size - read, len);
        std::memcpy(buffer, data + read, len);
        read += len;
        return len;
      },
      /*type_resolver=*/nullptr, /*obj_loader=*/nullptr,
      [&](const std::string& name) {
        auto [ptr, size] = reader.getRecord("data/" + name);
        out.record_bytes[ptr.get()] = size;
        return std::move(ptr);
      },
      /*device=*/c10::nullopt);
  unpickler.set_version(reader.version());
  out.value = unpickler.parse_ivalue();
  return out;
}

}  // namespace gp
