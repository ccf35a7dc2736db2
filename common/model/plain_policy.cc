#include "model/plain_policy.h"

#include <torch/torch.h>

#include <vector>

#include "features/feature_batch.h"
#include "model/policy_file.h"
#include "model/torch_archive.h"
#include "util/atomic_file.h"
#include "util/json_writer.h"
#include "util/proto_json.h"

namespace gp {

void save_state_dict_file(const std::string& path, const graphprox::proto::PolicyWeights& weights) {
  const c10::Dict<std::string, torch::Tensor> state = state_dict_of(weights);
  const std::vector<char> data = pickle_save_untagged(state);
  write_file_atomically(path, std::string_view(data.data(), data.size()));
}

void save_policy_metadata(const std::string& path, const graphprox::proto::PolicyWeights& weights,
                          const PolicyDecoding& decoding, const std::string& state_dict_file) {
  graphprox::proto::PolicyWeights settings = weights;
  settings.clear_tensors();
  JsonWriter w;
  w.begin_object();
  w.key("format").value("graphprox-policy-metadata");
  w.key("format_version").value(1);
  w.key("version").value(static_cast<unsigned long long>(weights.version()));
  w.key("kind").value(weights.has_mappo_cnn() ? "mappo_cnn" : "graphprox");
  w.key("state_dict").value(state_dict_file);
  // The PolicyWeights message without its tensors, as the policy file's
  // "model" entry: {"model" or "mappo_cnn": settings, "features": ...}.
  w.key("model");
  write_proto_json(settings, w);
  w.key("decoding").begin_object();
  w.key("mode").value(decoding.mode);
  w.key("temperature").value(decoding.temperature);
  w.key("order").value(decoding.order);
  w.end_object();
  // features/feature_batch.h: the channel and feature order the network reads.
  w.key("feature_layout").begin_object();
  w.key("node_channels").begin_array();
  for (const char* c : {"free", "aisle", "pick", "station", "intersection", "degree", "robot",
                        "goal", "done_robot"})
    w.value(c);
  if (weights.features().direction_channels())
    for (const char* c : {"direction_north", "direction_east", "direction_south", "direction_west"})
      w.value(c);
  const bool priority = weights.features().priority();
  if (priority) {
    w.value("priority_elapsed");
    w.value("priority_tie");
  }
  w.end_array();
  w.key("robot_features").begin_array();
  for (const char* f :
       {"goal_dx", "goal_dy", "distance", "distance_delta_wait", "distance_delta_north",
        "distance_delta_east", "distance_delta_south", "distance_delta_west", "at_goal", "x", "y"})
    w.value(f);
  if (priority) {
    w.value("priority_elapsed");
    w.value("priority_tie");
  }
  w.end_array();
  w.key("actions").begin_array();
  for (const char* a : {"wait", "north", "east", "south", "west"}) w.value(a);
  w.end_array();
  w.key("inputs").begin_object();
  w.key("node").value("float32 [B, C, H, W]");
  w.key("free_mask").value("float32 [H, W]");
  w.key("robot").value(priority ? "float32 [B, N, 13]" : "float32 [B, N, 11]");
  w.key("robot_cell").value("int64 [B, N], y * W + x");
  w.key("action_mask").value("uint8 [B, N, 5], 1 = legal");
  w.end_object();
  w.end_object();
  w.key("tensors").begin_object();
  for (const auto& t : weights.tensors()) {
    w.key(t.name()).begin_array();
    for (int64_t d : t.shape()) w.value(static_cast<long long>(d));
    w.end_array();
  }
  w.end_object();
  w.end_object();
  write_file_atomically(path, w.str() + "\n");
}

}  // namespace gp
