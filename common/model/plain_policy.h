#pragma once
// What `graphprox export` writes beside the policy file: the tensors alone
// and a description anyone can read without torch (policy files written
// before model/plain_pickle.h need weights_only=False, which PyTorch 2.6
// stopped giving by default; these never do):
//   <stem>.state_dict.pt  {parameter or buffer name: float32 tensor} and
//                         nothing else, which torch.load(path,
//                         weights_only=True) accepts
//   <stem>.json           what the tensors are: the model kind and settings,
//                         the policy version, the feature layout the network
//                         reads and the recommended decoding
// deploy/python/load_policy.py rebuilds the network from the pair (and
// writes TorchScript of it with --torchscript).

#include <string>

#include "model/policy_file.h"
#include "wire.pb.h"

namespace gp {

// Both throw std::runtime_error naming the path when it cannot be written.
void save_state_dict_file(const std::string& path, const graphprox::proto::PolicyWeights& weights);
void save_policy_metadata(const std::string& path, const graphprox::proto::PolicyWeights& weights,
                          const PolicyDecoding& decoding, const std::string& state_dict_file);

}  // namespace gp
