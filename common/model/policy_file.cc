#include "model/policy_file.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "model/policy_weights.h"
#include "model/torch_archive.h"
#include "util/atomic_file.h"
#include "util/input_error.h"

namespace gp {

c10::Dict<std::string, torch::Tensor> state_dict_of(
    const graphprox::proto::PolicyWeights& weights) {
  c10::Dict<std::string, torch::Tensor> state;
  for (const auto& t : weights.tensors()) {
    const std::vector<int64_t> shape(t.shape().begin(), t.shape().end());
    state.insert(
        t.name(),
        torch::from_blob(const_cast<char*>(t.data().data()), shape, torch::kFloat32).clone());
  }
  return state;
}
namespace {

namespace pb = google::protobuf;
using Dict = c10::impl::GenericDict;

constexpr const char* kFormat = "graphprox-policy";
constexpr int64_t kFormatVersion = 1;

std::string shape_string(c10::IntArrayRef shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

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

// The tensor `value` after checking what use makes of it: its dtype, number
// of dimensions, that it is dense and that its storage holds every element
// (a zip record shorter than the size the archive declares leaves a tensor
// whose shape promises more bytes than its storage has).
using RecordBytes = std::map<const void*, size_t>;

torch::Tensor checked_tensor(const std::string& path, const std::string& name,
                             const c10::IValue& value, torch::ScalarType dtype, int64_t dims,
                             const RecordBytes& records) {
  const auto bad = [&](const std::string& what) {
    throw InputError(path, 0, "\"" + name + "\" " + what);
  };
  if (!value.isTensor()) bad("is not a tensor");
  const torch::Tensor t = value.toTensor();
  if (t.layout() != torch::kStrided || !t.has_storage()) bad("is not a dense tensor");
  if (t.scalar_type() != dtype)
    bad(std::string("is ") + c10::toString(t.scalar_type()) + ", expected " + c10::toString(dtype));
  if (t.dim() != dims)
    bad("has " + std::to_string(t.dim()) + " dimensions, expected " + std::to_string(dims));
  if (!t.is_contiguous()) bad("is not contiguous");
  if (t.storage_offset() < 0) bad("has a negative storage offset");
  const uint64_t need =
      (static_cast<uint64_t>(t.storage_offset()) + static_cast<uint64_t>(t.numel())) *
      t.element_size();
  if (need > 0) {
    // The storage claims what the pickle declares; the record says what is there.
    const auto record = records.find(t.storage().data());
    if (record == records.end()) bad("is not backed by a record of the file");
    const uint64_t have = std::min<uint64_t>(record->second, t.storage().nbytes());
    if (need > have)
      bad("needs " + std::to_string(need) + " bytes, its record holds " + std::to_string(have) +
          " (the file is truncated or damaged)");
  }
  if (t.is_floating_point() && t.numel() > 0 && !torch::isfinite(t).all().item<bool>())
    bad("holds a non-finite value");
  return t;
}

// "state_dict" is what Python runs, "weights_proto" what C++ runs: they must
// be the same tensors, bit for bit.
void check_state_dict(const std::string& path, const c10::IValue& value,
                      const graphprox::proto::PolicyWeights& weights, const RecordBytes& records) {
  if (!value.isGenericDict()) throw InputError(path, 0, "\"state_dict\" is not a dict");
  const Dict state = value.toGenericDict();
  if (state.size() != static_cast<size_t>(weights.tensors_size()))
    throw InputError(path, 0,
                     "\"state_dict\" has " + std::to_string(state.size()) +
                         " tensors, \"weights_proto\" " + std::to_string(weights.tensors_size()));
  for (const auto& t : weights.tensors()) {
    const std::string name = "state_dict." + t.name();
    if (!state.contains(t.name())) throw InputError(path, 0, "\"" + name + "\" is missing");
    const torch::Tensor s =
        checked_tensor(path, name, state.at(t.name()), torch::kFloat32, t.shape_size(), records);
    const std::vector<int64_t> shape(t.shape().begin(), t.shape().end());
    if (s.sizes().vec() != shape ||
        static_cast<size_t>(s.numel()) * sizeof(float) != t.data().size() ||
        std::memcmp(s.data_ptr(), t.data().data(), t.data().size()) != 0)
      throw InputError(path, 0, "\"" + name + "\" differs from the tensor in \"weights_proto\"");
  }
}

std::optional<PolicyDecoding> read_decoding(const std::string& path, const Dict& root,
                                            const RecordBytes& records) {
  if (!root.contains("decoding")) return std::nullopt;
  const c10::IValue v = root.at("decoding");
  if (!v.isGenericDict()) throw InputError(path, 0, "\"decoding\" is not a dict");
  const Dict d = v.toGenericDict();
  PolicyDecoding out;
  if (!d.contains("mode") || !d.at("mode").isString())
    throw InputError(path, 0, "\"decoding\" lacks the string \"mode\"");
  out.mode = d.at("mode").toStringRef();
  const c10::IValue t = d.contains("temperature") ? d.at("temperature") : c10::IValue();
  if (t.isDouble()) {
    out.temperature = t.toDouble();
  } else if (t.isTensor()) {
    out.temperature =
        checked_tensor(path, "decoding.temperature", t, torch::kFloat64, 0, records).item<double>();
  } else {
    throw InputError(path, 0, "\"decoding\" lacks the number \"temperature\"");
  }
  if (d.contains("order")) {  // files written before ranked decoding lack it
    if (!d.at("order").isString())
      throw InputError(path, 0, "\"decoding\".\"order\" is not a string");
    out.order = d.at("order").toStringRef();
  }
  try {
    validate(out);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, e.what());
  }
  return out;
}

// The probe, every tensor checked and the shapes consistent with each other:
// node [B, C, H, W], free_mask [H, W], cell_of_node [V], edge_index [2, E],
// robot [B, N, 11 or 13], robot_cell and robot_node [B, N], action_mask [B, N, 5],
// logits [B, N, 5], values [B, N]. Index ranges are the network's to check.
PolicyProbe read_probe(const std::string& path, const c10::IValue& value,
                       const RecordBytes& records) {
  if (!value.isGenericDict()) throw InputError(path, 0, "\"probe\" is not a dict");
  const Dict p = value.toGenericDict();
  if (!p.contains("inputs") || !p.at("inputs").isGenericDict())
    throw InputError(path, 0, "probe lacks \"inputs\"");
  const Dict in = p.at("inputs").toGenericDict();
  const auto tensor = [&](const Dict& d, const char* key, torch::ScalarType dtype, int64_t dims) {
    const std::string name = std::string("probe.") + key;
    if (!d.contains(key)) throw InputError(path, 0, "probe lacks the tensor \"" + name + "\"");
    return checked_tensor(path, name, d.at(key), dtype, dims, records);
  };
  PolicyProbe out;
  ModelInputs& m = out.inputs;
  m.node = tensor(in, "node", torch::kFloat32, 4);
  m.free_mask = tensor(in, "free_mask", torch::kFloat32, 2);
  m.cell_of_node = tensor(in, "cell_of_node", torch::kInt64, 1);
  m.edge_index = tensor(in, "edge_index", torch::kInt64, 2);
  m.robot = tensor(in, "robot", torch::kFloat32, 3);
  m.robot_cell = tensor(in, "robot_cell", torch::kInt64, 2);
  m.robot_node = tensor(in, "robot_node", torch::kInt64, 2);
  m.action_mask = tensor(in, "action_mask", torch::kUInt8, 3);
  out.outputs.logits = tensor(p, "logits", torch::kFloat32, 3);
  out.outputs.values = tensor(p, "values", torch::kFloat32, 2);

  const int64_t b = m.node.size(0), h = m.node.size(2), w = m.node.size(3);
  const int64_t n = m.robot.size(1);
  const auto expect = [&](const char* name, const torch::Tensor& t, std::vector<int64_t> shape) {
    if (t.sizes().vec() != shape)
      throw InputError(path, 0,
                       std::string("probe.") + name + " has shape " + shape_string(t.sizes()) +
                           ", expected " + shape_string(shape) +
                           " (from probe.node and probe.robot)");
  };
  if (b < 1 || n < 1) throw InputError(path, 0, "the probe holds no scene or no robot");
  expect("free_mask", m.free_mask, {h, w});
  if (m.edge_index.size(0) != 2)
    throw InputError(
        path, 0,
        "probe.edge_index has shape " + shape_string(m.edge_index.sizes()) + ", expected [2, E]");
  // R = 11, or 13 with the priority features; whether it is the network's
  // is check_probe's to find.
  const int64_t r = m.robot.size(2) == kNumRobotFeatures + kNumPriorityFeatures
                        ? kNumRobotFeatures + kNumPriorityFeatures
                        : kNumRobotFeatures;
  expect("robot", m.robot, {b, n, r});
  expect("robot_cell", m.robot_cell, {b, n});
  expect("robot_node", m.robot_node, {b, n});
  expect("action_mask", m.action_mask, {b, n, kNumActions});
  expect("logits", out.outputs.logits, {b, n, kNumActions});
  expect("values", out.outputs.values, {b, n});
  return out;
}

// Runs `net` on the probe's inputs and returns the largest difference from
// the recorded outputs; InputError naming the path, the difference and the
// tolerance when one exceeds kProbeTolerance + 1e-4 |recorded|.
double check_probe(const std::string& path, ActorCriticImpl& net, const PolicyProbe& probe) {
  ModelOutput got;
  try {
    torch::NoGradGuard no_grad;
    got = net.forward(probe.inputs);
  } catch (const c10::Error& e) {
    throw InputError(path, 0, "the probe's inputs do not fit the network (" + e.msg() + ")");
  }
  double worst = 0.0;
  bool within = true;
  for (const auto& [ours, theirs] :
       {std::pair(got.logits, probe.outputs.logits), std::pair(got.values, probe.outputs.values)}) {
    if (ours.sizes() != theirs.sizes())
      throw InputError(path, 0, "the network's outputs do not have the probe's shapes");
    const torch::Tensor diff = (ours - theirs).abs();
    worst = std::max(worst, diff.max().item<double>());
    within = within && (diff <= kProbeTolerance + 1e-4 * theirs.abs()).all().item<bool>();
  }
  if (!within) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the network does not reproduce the file's probe: largest difference %.6g, "
                  "tolerance %g + 1e-4 x |value| (altered weights or probe)",
                  worst, kProbeTolerance);
    throw InputError(path, 0, text);
  }
  return worst;
}

}  // namespace

PolicyProbe make_probe(ActorCriticImpl& net, const ModelInputs& in) {
  PolicyProbe probe;
  probe.inputs.node = in.node.clone();
  probe.inputs.free_mask = in.free_mask.clone();
  probe.inputs.cell_of_node = in.cell_of_node.clone();
  probe.inputs.edge_index = in.edge_index.clone();
  probe.inputs.robot = in.robot.clone();
  probe.inputs.robot_cell = in.robot_cell.clone();
  probe.inputs.robot_node = in.robot_node.clone();
  probe.inputs.action_mask = in.action_mask.clone();
  torch::NoGradGuard no_grad;
  ModelOutput out = net.forward(probe.inputs);
  probe.outputs.logits = out.logits.contiguous();
  probe.outputs.values = out.values.contiguous();
  return probe;
}

void save_policy_file(const std::string& path, const graphprox::proto::PolicyWeights& weights,
                      const PolicyProbe& probe, const std::optional<PolicyDecoding>& decoding) {
  Dict root = make_dict();
  root.insert("format", std::string(kFormat));
  root.insert("format_version", kFormatVersion);
  root.insert("version", static_cast<int64_t>(weights.version()));
  root.insert("model", message_to_dict(weights, "version"));

  const c10::Dict<std::string, torch::Tensor> state = state_dict_of(weights);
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

  if (decoding) {
    // The spec only when ranked: files with any settings, even ones the
    // network refuses, still save a plain decoding (the Python loader's tests).
    validate(*decoding);
    if (decoding->order != "simultaneous") validate(*decoding, weights_spec(weights));
    Dict d = make_dict();
    d.insert("mode", decoding->mode);
    // A 0-dim float64 tensor, not a float: torch 1.13's weights_only
    // unpickler has no BINFLOAT.
    d.insert("temperature", torch::tensor(decoding->temperature, torch::kFloat64));
    // Only when ranked, so files that decode as before stay as they were.
    if (decoding->order != "simultaneous") d.insert("order", decoding->order);
    root.insert("decoding", d);
  }

  const std::vector<char> data = pickle_save_untagged(root);
  write_file_atomically(path, std::string_view(data.data(), data.size()));
}

PolicyDecoding trained_decoding(const ModelSpec& spec) {
  PolicyDecoding d;
  if (spec.kind == ModelKind::kGraphProx && spec.graphprox.ranked_intents)
    d.order = spec.graphprox.reserved_intents ? "reserved" : "ranked";
  return d;
}

void validate(const PolicyDecoding& d) {
  if (d.mode != "sample" && d.mode != "argmax")
    throw std::invalid_argument("decoding.mode must be \"sample\" or \"argmax\", got \"" + d.mode +
                                "\"");
  if (!(d.temperature >= 0.01 && d.temperature <= 100.0))
    throw std::invalid_argument("decoding.temperature must be in [0.01, 100], got " +
                                std::to_string(d.temperature));
  if (d.order != "simultaneous" && d.order != "ranked" && d.order != "reserved")
    throw std::invalid_argument(
        "decoding.order must be \"simultaneous\", \"ranked\" or \"reserved\", got \"" + d.order +
        "\"");
}

bool can_decode_ranked(const ModelSpec& spec) {
  return spec.kind == ModelKind::kGraphProx && spec.graphprox.intent_rounds > 0;
}

void validate(const PolicyDecoding& d, const ModelSpec& spec) {
  validate(d);
  if (d.order != "simultaneous" && !can_decode_ranked(spec))
    throw std::invalid_argument(
        "decoding.order \"" + d.order +
        "\" needs a graphprox network with intent exchange (model.graphprox.intent_rounds > 0); "
        "this one is a " +
        to_string(spec.kind) + " network" +
        (spec.kind == ModelKind::kGraphProx ? " without intent rounds" : ""));
}

PolicyFile load_policy_file(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, std::string("cannot read the policy file (") + e.what() + ")");
  }
  return parse_policy_file(text, path);
}

PolicyFile parse_policy_file(const std::string& text, const std::string& path) {
  Dict root = make_dict();
  RecordBytes records;
  try {
    LoadedArchive archive = pickle_load_sized(text);
    if (!archive.value.isGenericDict()) throw InputError(path, 0, "not a GraphProx policy file");
    root = archive.value.toGenericDict();
    records = std::move(archive.record_bytes);
  } catch (const c10::Error& e) {
    throw InputError(path, 0, "not a GraphProx policy file (" + e.msg() + ")");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // LibTorch's unpickler also throws std::out_of_range and the like on a
    // damaged pickle (found by fuzz/fuzz_policy_file).
    throw InputError(path, 0, std::string("not a GraphProx policy file (") + e.what() + ")");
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
  const torch::Tensor blob =
      checked_tensor(path, "weights_proto", get("weights_proto"), torch::kUInt8, 1, records);
  if (blob.numel() > std::numeric_limits<int>::max() ||
      !out.weights.ParseFromArray(blob.data_ptr(), static_cast<int>(blob.numel())))
    throw InputError(path, 0, "\"weights_proto\" is not a PolicyWeights message");
  check_state_dict(path, get("state_dict"), out.weights, records);
  out.decoding = read_decoding(path, root, records);
  out.probe = read_probe(path, get("probe"), records);

  try {
    out.model = model_from_weights(out.weights);
  } catch (const WeightsError& e) {
    throw InputError(path, 0, std::string("\"weights_proto\": ") + e.what());
  }
  if (out.decoding) {
    try {
      validate(*out.decoding, out.model.spec);
    } catch (const std::invalid_argument& e) {
      throw InputError(path, 0, e.what());
    }
  }
  out.model.net->eval();
  out.probe_difference = check_probe(path, *out.model.net, out.probe);
  return out;
}

}  // namespace gp
