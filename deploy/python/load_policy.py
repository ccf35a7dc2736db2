#!/usr/bin/python3
"""Load a GraphProx policy file in stock PyTorch and check it.

    /usr/bin/python3 deploy/python/load_policy.py POLICY [--check] [--tolerance 1e-5]
                                                         [--torchscript OUT]

A policy file is what `graphprox export` writes (format: common/model/policy_file.h):
a dict with the model settings, the state dict and a probe (one sample input
and the C++ outputs for it). This script rebuilds the network in PyTorch from
the settings alone (the GraphProx GNN, common/model/graphprox_net.h, or the
MAPPO CNN baseline, common/model/mappo_cnn.h; a setting missing from the file
takes the default proto/config.proto documents), loads the state dict
strictly, and with --check runs the probe and prints the largest absolute
difference from the C++ outputs; it exits 1 when that exceeds the tolerance
and 2 when the file is not a policy file. The file loads with
torch.load(weights_only=True) (files exported before GraphProx wrote them
without type tags need weights_only=False, which this script then uses).
POLICY may also be the metadata file `graphprox export` writes beside it
(policy.json, with the plain policy.state_dict.pt); that pair has no probe.
With --torchscript the network is also written as TorchScript
(torch.jit.load(OUT) then runs it on the tensors node, free_mask, robot,
robot_cell, action_mask, in that order).
Import it to use a trained policy from Python:

    from load_policy import Policy
    policy = Policy.load("policy.pt")               # or "policy.json"
    actions = policy.act(map_rows, positions, goals) # (x, y) cells; one action per robot
    # 0 wait, 1 north (y - 1), 2 east, 3 south, 4 west; mode="argmax" for the
    # most likely action, else the decoding the file records (sample, T = 1)

or the network alone: net, info = load_policy(path); logits, values =
net(inputs), inputs being the dict of tensors the probe shows
(common/features/feature_batch.h; observation.py builds them from a scene).
Needs only Debian's python3-torch.
"""

import argparse
import json
import math
import os
import sys

import torch
import torch.nn.functional as F
from torch import nn

MASKED_LOGIT = -1e9
NUM_ACTIONS = 5
NUM_ROBOT_FEATURES = 11
ROBOT_GOAL_DX, ROBOT_GOAL_DY = 0, 1  # robot features (gx - x) / W, (gy - y) / H
NUM_BASE_NODE_CHANNELS = 9
NUM_DIRECTION_CHANNELS = 4


class PolicyFileError(Exception):
    pass


def setting(cfg, key, default, lo=None, hi=None):
    """cfg[key], or the proto's documented default when the file leaves it out."""
    value = cfg.get(key, default)
    if lo is not None and not (isinstance(value, int) and lo <= value <= hi):
        raise PolicyFileError("%s must be an integer in %d..%d, got %r" % (key, lo, hi, value))
    return value


def mlp(inputs, hidden, outputs):
    return nn.Sequential(nn.Linear(inputs, hidden), nn.ReLU(), nn.Linear(hidden, hidden),
                         nn.ReLU(), nn.Linear(hidden, outputs))


class GraphProxNet(nn.Module):
    """The GNN of common/model/graphprox_net.h (its dense message-passing path)."""

    def __init__(self, cfg, node_channels):
        super().__init__()
        self.layers = int(setting(cfg, "layers", 3, 0, 64))
        self.width = int(setting(cfg, "width", 32, 1, 4096))
        self.radius = int(setting(cfg, "actor_radius", 2, 0, 32))
        self.update = setting(cfg, "update", "linear")
        self.critic_kind = setting(cfg, "critic", "per_robot")
        if setting(cfg, "aggregation", "mean") != "mean":
            raise PolicyFileError("unknown aggregation %r" % cfg.get("aggregation"))
        if self.update not in ("linear", "gru"):
            raise PolicyFileError("unknown message update %r" % self.update)
        if self.critic_kind not in ("per_robot", "team"):
            raise PolicyFileError("unknown critic %r" % self.critic_kind)
        if setting(cfg, "intent_rounds", 0, 0, 4):
            raise PolicyFileError("this policy exchanges intents (intent_rounds %d), which this "
                                  "script does not implement; run it with graphprox eval" %
                                  cfg["intent_rounds"])
        f, hidden = self.width, int(setting(cfg, "hidden", 64, 1, 4096))
        self.encoder = nn.Linear(node_channels, f)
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


def conv_stack(inputs, channels, layers, stride, padding):
    """`layers` x (3x3 convolution, relu), named like the C++ Sequential."""
    stack = []
    for k in range(layers):
        conv = nn.Conv2d(inputs if k == 0 else channels, channels, 3, stride, padding)
        stack += [conv, nn.ReLU()]
    return nn.Sequential(*stack)


class MappoCnn(nn.Module):
    """The MAPPO CNN baseline of common/model/mappo_cnn.h."""

    def __init__(self, cfg, node_channels):
        super().__init__()
        self.radius = int(setting(cfg, "window_radius", 5, 1, 32))
        k = int(setting(cfg, "channels", 32, 1, 1024))
        conv_layers = int(setting(cfg, "conv_layers", 2, 1, 16))
        critic_conv_layers = int(setting(cfg, "critic_conv_layers", 3, 1, 16))
        hidden = int(setting(cfg, "hidden", 64, 1, 4096))
        if conv_layers > self.radius:
            raise PolicyFileError("conv_layers (%d) must be <= window_radius (%d)" %
                                  (conv_layers, self.radius))
        side = 2 * self.radius + 1 - 2 * conv_layers
        self.actor_conv = conv_stack(node_channels + 1, k, conv_layers, 1, 0)
        self.actor = mlp(k * side * side + NUM_ROBOT_FEATURES, hidden, NUM_ACTIONS)
        self.critic_conv = conv_stack(node_channels, k, critic_conv_layers, 2, 1)
        self.critic = mlp(2 * k + NUM_ROBOT_FEATURES, hidden, 1)

    def windows(self, inputs):
        """Each robot's window as [B * N, C + 1, 2r+1, 2r+1], channel C its own goal."""
        node, robot, cell = inputs["node"], inputs["robot"], inputs["robot_cell"]
        b, c, h, w = node.shape
        n, r = robot.shape[1], self.radius
        side, wp = 2 * r + 1, w + 2 * r
        padded = F.pad(node.permute(0, 2, 3, 1), (0, 0, r, r, r, r)).reshape(b, (h + 2 * r) * wp, c)
        top_left = torch.div(cell, w, rounding_mode="floor") * wp + cell.remainder(w)
        ar = torch.arange(side)
        offsets = (ar.unsqueeze(1) * wp + ar.unsqueeze(0)).reshape(-1)
        index = (top_left.unsqueeze(-1) + offsets).reshape(b, n * side * side)
        window = padded.gather(1, index.unsqueeze(-1).expand(-1, -1, c)).reshape(
            b, n, side * side, c)
        # The goal offsets scaled back to cells are exact integers after rounding.
        dx = (robot[:, :, ROBOT_GOAL_DX] * w).round().long()
        dy = (robot[:, :, ROBOT_GOAL_DY] * h).round().long()
        inside = (dx.abs() <= r) & (dy.abs() <= r)
        goal_index = ((dy + r) * side + dx + r).clamp(0, side * side - 1)
        goal_plane = torch.zeros(b, n, side * side, dtype=window.dtype).scatter_(
            2, goal_index.unsqueeze(-1), inside.to(window.dtype).unsqueeze(-1))
        return torch.cat([window, goal_plane.unsqueeze(-1)], -1).view(
            b * n, side, side, c + 1).permute(0, 3, 1, 2)

    def forward(self, inputs):
        robot, mask = inputs["robot"], inputs["action_mask"]
        b, n = robot.shape[0], robot.shape[1]
        code = self.actor_conv(self.windows(inputs)).reshape(b, n, -1)
        logits = self.actor(torch.cat([code, robot], -1)).masked_fill(mask == 0, MASKED_LOGIT)
        grid = self.critic_conv(inputs["node"])
        readout = torch.cat([grid.mean((2, 3)), grid.amax((2, 3))], -1)
        state = torch.cat([readout.unsqueeze(1).expand(-1, n, -1), robot], -1)
        return logits, self.critic(state).squeeze(-1)


def model_settings(info):
    """(kind, settings, node channels) from the file's "model" entry (a
    PolicyWeights message: the GNN under "model", the CNN under "mappo_cnn")."""
    model = info.get("model")
    if not isinstance(model, dict):
        raise PolicyFileError('the file has no "model" settings')
    features = model.get("features", {})
    if not isinstance(features, dict):
        raise PolicyFileError('the "features" settings are not a dict')
    channels = NUM_BASE_NODE_CHANNELS
    if features.get("direction_channels", False):
        channels += NUM_DIRECTION_CHANNELS
    for key, kind in (("model", "graphprox"), ("mappo_cnn", "mappo_cnn")):
        if key in model:
            settings = model[key]
            if not isinstance(settings, dict):
                raise PolicyFileError('the "%s" settings are not a dict' % key)
            if settings.get("node_channels", channels) != channels:
                raise PolicyFileError("node_channels must be %d (the featuriser's), got %r" %
                                      (channels, settings["node_channels"]))
            return kind, settings, channels
    raise PolicyFileError("the file names no known network: %s" % sorted(model))


def build_network(kind, settings, node_channels):
    if kind == "graphprox":
        return GraphProxNet(settings, node_channels)
    if kind == "mappo_cnn":
        return MappoCnn(settings, node_channels)
    raise PolicyFileError("this script does not know the model %r" % kind)


def torch_load(path, weights_only):
    """torch.load on any PyTorch from 1.13 on (weights_only became the
    default in 2.6)."""
    try:
        return torch.load(path, map_location="cpu", weights_only=weights_only)
    except TypeError:  # a PyTorch before weights_only existed
        return torch.load(path, map_location="cpu")


def load_metadata(path):
    """The file's dict from the metadata JSON and the plain state dict beside it."""
    try:
        with open(path) as f:
            info = json.load(f)
    except (OSError, ValueError) as e:
        raise PolicyFileError("%s: not a policy metadata file (%s)" % (path, e)) from e
    if not isinstance(info, dict) or info.get("format") != "graphprox-policy-metadata":
        raise PolicyFileError("%s: not a GraphProx policy metadata file" % path)
    if info.get("format_version") != 1:
        raise PolicyFileError("%s: unsupported format version %r" %
                              (path, info.get("format_version")))
    weights = os.path.join(os.path.dirname(path), str(info.get("state_dict", "")))
    try:
        info["state_dict"] = torch_load(weights, weights_only=True)
    except Exception as e:  # torch.load raises many kinds for a bad file
        raise PolicyFileError("%s: cannot load the state dict %s (%s)" % (path, weights, e)) from e
    return info


def load_policy(path):
    """(network in eval mode, the file's dict). Raises PolicyFileError."""
    if path.endswith(".json"):
        info = load_metadata(path)
    else:
        try:
            info = torch_load(path, weights_only=True)
        except Exception:  # noqa: BLE001 - files exported before the untagged archives
            try:
                info = torch_load(path, weights_only=False)
            except Exception as e:  # torch.load raises many kinds for a bad file
                raise PolicyFileError("%s: not a policy file (%s)" % (path, e)) from e
        if not isinstance(info, dict) or info.get("format") != "graphprox-policy":
            raise PolicyFileError("%s: not a GraphProx policy file" % path)
        if info.get("format_version") != 1:
            raise PolicyFileError("%s: unsupported format version %r" %
                                  (path, info.get("format_version")))
    kind, settings, node_channels = model_settings(info)
    net = build_network(kind, settings, node_channels)
    try:
        net.load_state_dict(info["state_dict"], strict=True)
    except (KeyError, RuntimeError, TypeError, AttributeError) as e:
        raise PolicyFileError("%s: state dict does not fit the %s model: %s" % (path, kind, e))
    net.eval()
    info["kind"] = kind
    return net, info


class Positional(nn.Module):
    """The network on positional tensors, the form TorchScript is traced in."""

    def __init__(self, net):
        super().__init__()
        self.net = net

    def forward(self, node, free_mask, robot, robot_cell, action_mask):
        return self.net({"node": node, "free_mask": free_mask, "robot": robot,
                         "robot_cell": robot_cell, "action_mask": action_mask})


def torchscript(net, inputs):
    """TorchScript of the network, traced on `inputs` (the dense path; sizes
    are traced, so other maps and fleet sizes run too: tests check it)."""
    args = tuple(inputs[k] for k in ("node", "free_mask", "robot", "robot_cell", "action_mask"))
    with torch.no_grad():
        return torch.jit.trace(Positional(net).eval(), args, check_trace=False)


class Policy:
    """A loaded policy that picks actions for a scene:
    Policy.load(path).act(map, positions, goals)."""

    def __init__(self, net, info):
        from observation import Featuriser, GridMap  # beside this file
        self.net, self.info = net, info
        self._grid_type, self._featuriser_type = GridMap, Featuriser
        self._featurisers = {}
        decoding = info.get("decoding") or {}
        self.mode = decoding.get("mode", "sample")
        self.temperature = float(decoding.get("temperature", 1.0))  # a 0-dim tensor in the file

    @classmethod
    def load(cls, path):
        return cls(*load_policy(path))

    def featuriser(self, grid):
        """The featuriser for a map (a GridMap or its rows), built once per map."""
        if not isinstance(grid, self._grid_type):
            grid = self._grid_type(list(grid))
        key = tuple(grid.rows)
        if key not in self._featurisers:
            self._featurisers[key] = self._featuriser_type.for_policy(grid, self.info)
        return self._featurisers[key]

    def logits(self, grid, positions, goals, done=None):
        inputs = self.featuriser(grid).inputs(positions, goals, done)
        with torch.no_grad():
            logits, _ = self.net(inputs)
        return logits[0], inputs

    def act(self, grid, positions, goals, done=None, mode=None, temperature=None,
            generator=None):
        """One action per robot (0 wait, 1 north, 2 east, 3 south, 4 west).
        mode "argmax" takes the most likely legal action (ties: the lowest);
        "sample" draws from softmax(logits / temperature). By default the
        decoding the policy file records, else sample at temperature 1."""
        logits, _ = self.logits(grid, positions, goals, done)
        mode = mode or self.mode
        if mode == "argmax":
            return logits.argmax(-1).tolist()
        if mode != "sample":
            raise ValueError("mode must be 'sample' or 'argmax', got %r" % mode)
        t = float(temperature or self.temperature)
        probs = torch.softmax(logits / t, -1)
        return torch.multinomial(probs, 1, generator=generator).squeeze(-1).tolist()


def check(net, info, tolerance):
    probe = info.get("probe")
    if probe is None:
        print("no probe to check (the metadata and state dict carry none)")
        return True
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
    parser.add_argument("--torchscript", metavar="OUT",
                        help="also write the network as TorchScript (torch.jit.load)")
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
    if args.torchscript:
        probe = info.get("probe")
        if probe is None:
            print("error: --torchscript traces the network on the probe: give the policy file",
                  file=sys.stderr)
            return 2
        torchscript(net, probe["inputs"]).save(args.torchscript)
        print("wrote %s (TorchScript: torch.jit.load)" % args.torchscript)
    return 0


if __name__ == "__main__":
    sys.exit(main())
