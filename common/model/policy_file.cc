#include "model/policy_file.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

#include <vector>

#include "util/atomic_file.h"
#include "util/input_error.h"

namespace gp {
namespace {

namespace pb = google::protobuf;
using Dict = c10::impl::GenericDict;

constexpr const char* kFormat = "graphprox-policy";
constexpr int64_t kFormatVersion = 1;

Dict make_dict() { return Dict(c10::StringType::get(), c10::AnyType::get()); }

c10::IValue field_value(const pb::Message& m, const pb::FieldDescriptor* f);

// Every set field of `m` (proto3 scalars: every field), nested messages as
// dicts and enums by name, so Python sees {"layers": 3, "update": "linear"}.
Dict message_to_dict(const pb::Message& m, const std::string& skip = "") {
  Dict d = make_dict();
  const pb::Descriptor* desc = m.GetDescriptor();
  const pb::Reflection* refl = m.GetReflection();
  for (int i = 0; i < desc->field_count(); ++i) {
    const pb::FieldDescriptor* f = desc->field(i);
    if (f->name() == skip || f->is_repeated()) continue;
    if (f->has_presence() && !refl->HasField(m, f)) continue;
    d.insert(f->name(), field_value(m, f));
  }
  return d;
}

c10::IValue field_value(const pb::Message& m, const pb::FieldDescriptor* f) {
  const pb::Reflection* refl = m.GetReflection();
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return static_cast<int64_t>(refl->GetInt32(m, f));
    case pb::FieldDescriptor::CPPTYPE_INT64:
      return refl->GetInt64(m, f);
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      return static_cast<int64_t>(refl->GetUInt32(m, f));
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return static_cast<int64_t>(refl->GetUInt64(m, f));
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      return refl->GetDouble(m, f);
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return static_cast<double>(refl->GetFloat(m, f));
    case pb::FieldDescriptor::CPPTYPE_BOOL:
      return refl->GetBool(m, f);
    case pb::FieldDescriptor::CPPTYPE_ENUM:
      return refl->GetEnum(m, f)->name();
    case pb::FieldDescriptor::CPPTYPE_STRING:
      return refl->GetString(m, f);
    case pb::FieldDescriptor::CPPTYPE_MESSAGE:
      return message_to_dict(refl->GetMessage(m, f));
  }
  return c10::IValue();
}

Dict inputs_to_dict(const ModelInputs& in) {
  Dict d = make_dict();
  d.insert("node", in.node);
  d.insert("free_mask", in.free_mask);
  d.insert("cell_of_node", in.cell_of_node);
  d.insert("edge_index", in.edge_index);
  d.insert("robot", in.robot);
  d.insert("robot_cell", in.robot_cell);
  d.insert("robot_node", in.robot_node);
  d.insert("action_mask", in.action_mask);
  return d;
}

}  // namespace

PolicyProbe make_probe(ActorCriticImpl& net, const ModelInputs& in) {
  PolicyProbe probe;
  probe.inputs = {in.node.clone(),       in.free_mask.clone(),  in.cell_of_node.clone(),
                  in.edge_index.clone(), in.robot.clone(),      in.robot_cell.clone(),
                  in.robot_node.clone(), in.action_mask.clone()};
  torch::NoGradGuard no_grad;
  ModelOutput out = net.forward(probe.inputs);
  probe.outputs = {out.logits.contiguous(), out.values.contiguous()};
  return probe;
}

void save_policy_file(const std::string& path, const graphprox::proto::PolicyWeights& weights,
                      const PolicyProbe& probe) {
  Dict root = make_dict();
  root.insert("format", std::string(kFormat));
  root.insert("format_version", kFormatVersion);
  root.insert("version", static_cast<int64_t>(weights.version()));
  root.insert("model", message_to_dict(weights, "version"));

  c10::Dict<std::string, torch::Tensor> state;
  for (const auto& t : weights.tensors()) {
    const std::vector<int64_t> shape(t.shape().begin(), t.shape().end());
    state.insert(
        t.name(),
        torch::from_blob(const_cast<char*>(t.data().data()), shape, torch::kFloat32).clone());
  }
  root.insert("state_dict", state);

  Dict probe_dict = make_dict();
  probe_dict.insert("inputs", inputs_to_dict(probe.inputs));
  probe_dict.insert("logits", probe.outputs.logits);
  probe_dict.insert("values", probe.outputs.values);
  root.insert("probe", probe_dict);

  const std::string bytes = weights.SerializeAsString();
  root.insert("weights_proto", torch::from_blob(const_cast<char*>(bytes.data()),
                                                {static_cast<int64_t>(bytes.size())}, torch::kUInt8)
                                   .clone());

  const std::vector<char> data = torch::pickle_save(root);
  write_file_atomically(path, std::string_view(data.data(), data.size()));
}

PolicyFile load_policy_file(const std::string& path) {
  std::vector<char> bytes;
  try {
    const std::string text = read_file(path);
    bytes.assign(text.begin(), text.end());
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, std::string("cannot read the policy file (") + e.what() + ")");
  }
  Dict root = make_dict();
  try {
    c10::IValue value = torch::pickle_load(bytes);
    if (!value.isGenericDict()) throw InputError(path, 0, "not a GraphProx policy file");
    root = value.toGenericDict();
  } catch (const c10::Error& e) {
    throw InputError(path, 0, "not a GraphProx policy file (" + e.msg() + ")");
  }
  const auto get = [&](const char* key) {
    if (!root.contains(key))
      throw InputError(path, 0, std::string("policy file lacks \"") + key + "\"");
    return root.at(key);
  };
  const c10::IValue format = get("format");
  if (!format.isString() || format.toStringRef() != kFormat)
    throw InputError(path, 0, "not a GraphProx policy file (format is not \"graphprox-policy\")");
  const c10::IValue version = get("format_version");
  if (!version.isInt() || version.toInt() != kFormatVersion)
    throw InputError(path, 0, "unsupported policy file format version (this build reads 1)");

  PolicyFile out;
  const c10::IValue blob = get("weights_proto");
  if (!blob.isTensor() || blob.toTensor().scalar_type() != torch::kUInt8 ||
      blob.toTensor().dim() != 1)
    throw InputError(path, 0, "\"weights_proto\" is not a uint8 vector");
  const torch::Tensor t = blob.toTensor().contiguous();
  if (!out.weights.ParseFromArray(t.data_ptr(), static_cast<int>(t.numel())))
    throw InputError(path, 0, "\"weights_proto\" is not a PolicyWeights message");

  const c10::IValue probe = get("probe");
  if (probe.isGenericDict()) {
    Dict p = probe.toGenericDict();
    const auto tensor = [&](Dict& d, const char* key) {
      if (!d.contains(key) || !d.at(key).isTensor())
        throw InputError(path, 0, std::string("probe lacks the tensor \"") + key + "\"");
      return d.at(key).toTensor();
    };
    if (!p.contains("inputs") || !p.at("inputs").isGenericDict())
      throw InputError(path, 0, "probe lacks \"inputs\"");
    Dict in = p.at("inputs").toGenericDict();
    out.probe.inputs = {tensor(in, "node"),         tensor(in, "free_mask"),
                        tensor(in, "cell_of_node"), tensor(in, "edge_index"),
                        tensor(in, "robot"),        tensor(in, "robot_cell"),
                        tensor(in, "robot_node"),   tensor(in, "action_mask")};
    out.probe.outputs = {tensor(p, "logits"), tensor(p, "values")};
  } else {
    throw InputError(path, 0, "\"probe\" is not a dict");
  }
  return out;
}

}  // namespace gp
