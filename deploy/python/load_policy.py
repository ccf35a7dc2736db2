#!/usr/bin/python3
"""Load a GraphProx policy file in stock PyTorch and check it.

    /usr/bin/python3 deploy/python/load_policy.py POLICY [--check] [--tolerance 1e-5]

A policy file is what `graphprox export` writes (format: common/model/policy_file.h):
a dict with the model settings, the state dict and a probe (one sample input
and the C++ outputs for it). This script rebuilds the network in PyTorch from
the settings alone, loads the state dict strictly, and with --check runs the
probe and prints the largest absolute difference from the C++ outputs; it
exits 1 when that exceeds the tolerance and 2 when the file is not a policy
file. Import it to use a trained policy from Python:

    from load_policy import load_policy
    net, info = load_policy("policy.pt")
    logits, values = net(inputs)   # inputs: the dict of tensors the probe shows

Inputs follow common/features/feature_batch.h (node [B, C, H, W], robot
[B, N, 11], robot_cell [B, N], action_mask [B, N, 5], ...). Needs only
Debian's python3-torch.
"""

import argparse
import math
import sys

import torch
import torch.nn.functional as F
from torch import nn

MASKED_LOGIT = -1e9
NUM_ACTIONS = 5
NUM_ROBOT_FEATURES = 11


class PolicyFileError(Exception):
    pass


def mlp(inputs, hidden, outputs):
    return nn.Sequential(nn.Linear(inputs, hidden), nn.ReLU(), nn.Linear(hidden, hidden),
                         nn.ReLU(), nn.Linear(hidden, outputs))


class GraphProxNet(nn.Module):
    """The GNN of common/model/graphprox_net.h (its dense message-passing path)."""

    def __init__(self, cfg):
        super().__init__()
        self.layers = int(cfg["layers"])
        self.width = int(cfg["width"])
        self.radius = int(cfg["actor_radius"])
        self.update = cfg.get("update", "linear")
        self.critic_kind = cfg.get("critic", "per_robot")
        if cfg.get("aggregation", "mean") != "mean":
            raise PolicyFileError("unknown aggregation %r" % cfg.get("aggregation"))
        if self.update not in ("linear", "gru"):
            raise PolicyFileError("unknown message update %r" % self.update)
        if self.critic_kind not in ("per_robot", "team"):
            raise PolicyFileError("unknown critic %r" % self.critic_kind)
        f, hidden = self.width, int(cfg["hidden"])
        self.encoder = nn.Linear(int(cfg["node_channels"]), f)
        for k in range(self.layers):
            if self.update == "linear":
                setattr(self, "layer%d_self" % k, nn.Linear(f, f))
                setattr(self, "layer%d_nbr" % k, nn.Linear(f, f, bias=False))
            else:
                setattr(self, "layer%d_gru" % k, nn.GRUCell(f, f))
        side = 2 * self.radius + 1
        self.actor = mlp(side * side * f + NUM_ROBOT_FEATURES, hidden, NUM_ACTIONS)
        critic_in = 3 * f + NUM_ROBOT_FEATURES if self.critic_kind == "per_robot" else 2 * f
        self.critic = mlp(critic_in, hidden, 1)

    @staticmethod
    def neighbour_sum(x):
        """Sum of the 4-neighbours of every cell of x [B, H, W, F]."""
        p = F.pad(x, (0, 0, 1, 1, 1, 1))
        h, w = x.shape[1], x.shape[2]
        return (p[:, 0:h, 1:w + 1] + p[:, 2:h + 2, 1:w + 1] + p[:, 1:h + 1, 0:w] +
                p[:, 1:h + 1, 2:w + 2])

    def layer(self, k, h, m):
        if self.update == "linear":
            return torch.relu(getattr(self, "layer%d_self" % k)(h) +
                              getattr(self, "layer%d_nbr" % k)(m))
        f = self.width
        return getattr(self, "layer%d_gru" % k)(m.reshape(-1, f), h.reshape(-1, f)).view(h.shape)

    def forward(self, inputs):
        node, free = inputs["node"], inputs["free_mask"]
        robot, cell, mask = inputs["robot"], inputs["robot_cell"], inputs["action_mask"]
        b, _, h, w = node.shape
        n = robot.shape[1]
        f, r = self.width, self.radius
        mask4 = free.view(1, h, w, 1)
        degree = self.neighbour_sum(free.view(1, h, w, 1)).clamp_min(1)

        x = torch.relu(self.encoder(node.permute(0, 2, 3, 1))) * mask4
        for k in range(self.layers):
            x = self.layer(k, x, self.neighbour_sum(x) / degree) * mask4

        mean = x.sum((1, 2)) / free.sum()
        top = x.masked_fill(mask4 == 0, -math.inf).amax((1, 2))
        own = x.reshape(b, h * w, f).gather(1, cell.unsqueeze(-1).expand(-1, -1, f))

        side, wp = 2 * r + 1, w + 2 * r
        padded = F.pad(x, (0, 0, r, r, r, r)).reshape(b, (h + 2 * r) * wp, f)
        top_left = torch.div(cell, w, rounding_mode="floor") * wp + cell.remainder(w)
        ar = torch.arange(side)
        offsets = (ar.unsqueeze(1) * wp + ar.unsqueeze(0)).reshape(-1)
        index = (top_left.unsqueeze(-1) + offsets).reshape(b, n * side * side)
        window = padded.gather(1, index.unsqueeze(-1).expand(-1, -1, f)).reshape(b, n, -1)

        logits = self.actor(torch.cat([window, robot], -1)).masked_fill(mask == 0, MASKED_LOGIT)
        readout = torch.cat([mean, top], -1)
        if self.critic_kind == "per_robot":
            state = torch.cat([readout.unsqueeze(1).expand(-1, n, -1), own, robot], -1)
            values = self.critic(state).squeeze(-1)
        else:
            values = self.critic(readout).expand(b, n)
        return logits, values


def model_settings(info):
    """(kind, settings) from the file's "model" entry."""
    model = info.get("model")
    if not isinstance(model, dict):
        raise PolicyFileError('the file has no "model" settings')
    if "graphprox" in model:
        return "graphprox", model["graphprox"]
    if "model" in model:  # format 1 without a model choice: the GNN
        return "graphprox", model["model"]
    raise PolicyFileError("unknown model in the file: %s" % sorted(model))


def build_network(kind, settings):
    if kind == "graphprox":
        return GraphProxNet(settings)
    raise PolicyFileError("this script does not know the model %r" % kind)


def load_policy(path):
    """(network in eval mode, the file's dict). Raises PolicyFileError."""
    try:
        info = torch.load(path, map_location="cpu")
    except Exception as e:  # torch.load raises many kinds for a bad file
        raise PolicyFileError("%s: not a policy file (%s)" % (path, e)) from e
    if not isinstance(info, dict) or info.get("format") != "graphprox-policy":
        raise PolicyFileError("%s: not a GraphProx policy file" % path)
    if info.get("format_version") != 1:
        raise PolicyFileError("%s: unsupported format version %r" %
                              (path, info.get("format_version")))
    kind, settings = model_settings(info)
    net = build_network(kind, settings)
    try:
        net.load_state_dict(info["state_dict"], strict=True)
    except (KeyError, RuntimeError) as e:
        raise PolicyFileError("%s: state dict does not fit the %s model: %s" % (path, kind, e))
    net.eval()
    info["kind"] = kind
    return net, info


def check(net, info, tolerance):
    probe = info["probe"]
    with torch.no_grad():
        logits, values = net(probe["inputs"])
    d_logits = (logits - probe["logits"]).abs().max().item()
    d_values = (values - probe["values"]).abs().max().item()
    worst = max(d_logits, d_values)
    print("probe: %d scenes x %d robots; max |diff| logits %.3g, values %.3g (tolerance %g)" %
          (logits.shape[0], logits.shape[1], d_logits, d_values, tolerance))
    return worst <= tolerance


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("policy", help="policy file written by graphprox export")
    parser.add_argument("--check", action="store_true",
                        help="run the probe and compare with the C++ outputs")
    parser.add_argument("--tolerance", type=float, default=1e-5)
    args = parser.parse_args()
    torch.set_num_threads(1)
    try:
        net, info = load_policy(args.policy)
    except PolicyFileError as e:
        print("error: %s" % e, file=sys.stderr)
        return 2
    params = sum(p.numel() for p in net.parameters())
    print("%s: %s model, policy version %d, %d parameters" %
          (args.policy, info["kind"], info["version"], params))
    if args.check and not check(net, info, args.tolerance):
        print("error: the PyTorch network differs from the C++ outputs", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
