#pragma once
// The GraphProx actor-critic: a graph neural network over the warehouse's free
// cells, one policy and one value per robot. Built from a GraphProxConfig;
// reads the featuriser's tensors (features/feature_batch.h,
// features/map_tensors.h) wrapped by wrap_inputs().
//
//   node [B,C,H,W] - encoder: relu(Linear C->F) per node - h^0 [B,*,F]
//        |
//        +- K message-passing layers, m_i = mean_{j in N(i)} h_j (4-neighbours):
//        |    linear: h' = relu(W_self*h + W_nbr*m)      gru: h' = GRUCell(m, h)
//        |  dense path:  [B,H,W,F] grid, neighbour sum by a depthwise 3x3 cross
//        |               convolution (fixed kernel), / degree,
//        |               obstacle cells masked to 0 after every layer
//        |  sparse path: [B*V,F] node rows; [h, m] built by one CSR kernel
//        |               (m_i = sum over edges j->i of h_j / in-degree_i, from
//        |               edge_index; its backward multiplies by the transpose)
//        |  local path:  the sparse one on fewer rows, exactly: the floor's
//        |               embeddings once (no robot on it), and per scene,
//        |               layer k only for the nodes within k hops of a robot
//        |               or goal (model/local_rows.h)
//        |  all: W_self*h + W_nbr*m + b is one matmul of [h, m] with the two
//        |       weights concatenated at forward time; relu in place
//        v
//   h^K -+- actor, per robot i: the (2r+1)^2 window of h^K around its cell
//        |  (0 outside the map and on obstacles) (+) robot[i] (R = 11), built
//        |  by one gather kernel
//        |    -> Linear->H->relu->Linear->H->relu->Linear->5 -> logits, illegal = -1e9
//        |  intent exchange (intent_rounds T > 0), T times:
//        |    p = softmax(logits) of every robot, no gradient
//        |    intents_i = for each cell of robot i's window, the expected
//        |      number of other robots ending the step there under p, split
//        |      into those that outrank i and the rest (model/intent_windows.h)
//        |    logits = first logits + MLP(intents_i (+) p_i (+) h^K at robot i
//        |             (+) robot[i]) -> 5, illegal = -1e9
//        +- critic: readout = mean (+) max over all free nodes of h^K
//             per_robot: readout (+) h^K at robot i (the window's centre) (+) robot[i]
//                        -> MLP -> value_i
//             team:      readout -> MLP -> one value, broadcast to every robot
//
// Why intent exchange: robots that decide at once collide over a cell or
// both back off from it. PIBT decides in priority order, each robot seeing
// the moves of those above it; SCRIMP (Wang et al. 2023) lets its agents
// exchange messages before they act. One round shows each robot what the
// others intend, and which of them go first. Ranked, it also shows the
// moves those above have settled on, as PIBT's robots see them: two robots
// leaning towards one cell no longer both draw it. The correction MLP's last
// layer starts at 0, so a network with intents starts as the same network
// without them (load_network_weights starts one from the other).
//
// Why a per-robot value: MAPPO (Yu et al. 2022, "The Surprising Effectiveness
// of PPO in Cooperative Multi-Agent Games") found an agent-specific global
// state - the global readout plus the agent's own features - gave better
// value estimates than one shared team value; each robot's advantage then
// reflects its own situation (distance to its goal, local congestion) and not
// only the team's average. The team critic is kept for comparison.
//
// The paths share every parameter and agree to floating-point tolerance
// (graphprox_net_test, which also checks them against a plain
// re-implementation from this comment and the state-dict names). (+) is
// concatenation. Speed on the 40x40 warehouse (1,600 cells, 1,168 free), one
// thread (`graphprox bench model`): the sparse path was faster than the dense
// one for B = 1 inference and for a B = 64 forward + backward, also on a map
// without obstacles; the local one 1.6x faster than sparse at B = 64 x 30
// robots. MessagePassing::kAuto (the default) takes local where it is clearly
// less work (plan()), else sparse whenever the inputs carry edge_index and
// cell_of_node, else dense. The sparse one also serves
// graphs given only by an edge index; its actor windows still come from the
// grid (cell_of_node), so a non-grid graph needs another actor neighbourhood.
//
// Initialisation: orthogonal, gain sqrt(2) for hidden layers (encoder, W_self,
// W_nbr, MLP hidden layers), 0.01 for the policy head, 0 for the intent
// correction's last layer, 1 for the value head and for the GRU's matrices;
// every bias 0.

#include <torch/torch.h>

#include <cstdint>
#include <list>
#include <mutex>
#include <utility>
#include <vector>

#include "model/actor_critic.h"
#include "model/graph_ops.h"
#include "model/intent_windows.h"
#include "model/local_rows.h"
#include "modelspec/graphprox_config.h"

namespace gp {

// kAuto picks one of the others per forward call (choose_message_passing).
enum class MessagePassing { kDense, kSparse, kLocal, kAuto };
// "dense", "sparse", "local", "auto".
const char* to_string(MessagePassing mode);

class GraphProxNetImpl : public ActorCriticImpl {
 public:
  // Throws std::invalid_argument for an invalid config (see validate()).
  explicit GraphProxNetImpl(const GraphProxConfig& config);

  // Throws c10::Error when the inputs' shapes disagree with each other or
  // with the config (node channels).
  ModelOutput forward(const ModelInputs& in) override;

  const GraphProxConfig& config() const { return config_; }
  bool ranked() const override { return config_.ranked_intents; }
  bool reserved() const override { return config_.reserved_intents; }
  // Selects the message-passing implementation; parameters are unaffected.
  void set_message_passing(MessagePassing mode) { mode_ = mode; }
  MessagePassing message_passing() const { return mode_; }
  // The path forward() takes for these inputs: the set mode, or for kAuto
  // the one measured faster for this batch size and map.
  MessagePassing choose_message_passing(const ModelInputs& in) const;

 private:
  // Layer k's update from hm = [h, m] [M, 2F] and h [M, F]: linear
  // W_self h + W_nbr m + b (relu and mask are the caller's), or the GRU cell.
  torch::Tensor update(int k, const torch::Tensor& hm, const torch::Tensor& h);
  // Actor and critic from the final embeddings, the rows of [a; b] that
  // `cells` names, and the readout mean (+) max [B, 2F].
  ModelOutput heads(const ModelInputs& in, const torch::Tensor& a, const torch::Tensor& b,
                    const model_detail::CellRows& cells, const torch::Tensor& readout);
  // The last intent round under ranked decoding (ModelInputs::choose): the
  // robots choose wave by wave (model_detail::rank_waves), each reading the
  // moves chosen by the robots that outrank it. Returns the final logits
  // [B, N, 5] and sets `actions` [B, N].
  torch::Tensor ranked_round(const ModelInputs& in, const torch::Tensor& first,
                             const torch::Tensor& p, const torch::Tensor& own,
                             const torch::Tensor& illegal, model_detail::IntentScratch& scratch,
                             torch::Tensor& actions);
  // The path for these inputs, with what it has computed on the way.
  struct Plan {
    MessagePassing path = MessagePassing::kDense;
    model_detail::MeanOperator op;  // sparse and local
    model_detail::LocalRows rows;   // local
  };
  Plan plan(const ModelInputs& in) const;
  ModelOutput forward_dense(const ModelInputs& in);
  ModelOutput forward_sparse(const ModelInputs& in, const model_detail::MeanOperator& op);
  ModelOutput forward_local(const ModelInputs& in, const Plan& plan);
  // The floor's embeddings h^0..h^K from its node rows [V, C] (robot and goal
  // channels 0); without gradients kept for the next passes on the same
  // floor with the same parameters (floor_key).
  std::vector<torch::Tensor> floor_levels(const torch::Tensor& floor_in,
                                          const torch::Tensor& edge_index,
                                          const model_detail::MeanOperator& op);
  uint64_t floor_key(const torch::Tensor& floor_in, const torch::Tensor& edge_index) const;

  GraphProxConfig config_;
  MessagePassing mode_ = MessagePassing::kAuto;
  // The floors' embeddings kept by floor_levels, by key: as many floors as
  // an actor's environments usually play at once (one per environment).
  struct FloorLevels {
    static constexpr size_t kCapacity = 16;
    std::mutex mutex;
    std::list<std::pair<uint64_t, std::vector<torch::Tensor>>> floors;
  } floor_cache_;
  torch::nn::Linear encoder_{nullptr};
  std::vector<torch::nn::Linear> self_, nbr_;  // linear update, one per layer
  std::vector<torch::nn::GRUCell> gru_;        // gru update, one per layer
  torch::nn::Sequential actor_{nullptr};
  torch::nn::Sequential intent_{nullptr};  // with intent_rounds > 0
  torch::nn::Sequential critic_{nullptr};
};
TORCH_MODULE(GraphProxNet);

// Number of scalar parameters.
int64_t parameter_count(torch::nn::Module& module);

}  // namespace gp
