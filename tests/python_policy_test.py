#!/usr/bin/python3
"""The Python side of a policy (deploy/python) against the C++ one, on scenes
of a real episode of each committed policy:

  * observation.py's inputs equal the C++ featuriser's, and
    Policy.act(map, positions, goals, mode="argmax") picks the C++ argmax
    controller's actions (robots that have arrived included);
  * what `graphprox export` writes beside the policy file loads with
    torch.load(weights_only=True) and rebuilds the same network;
  * a network this script does not implement (intent exchange) is refused;
  * load_policy.py --torchscript gives a module torch.jit.load runs, with the
    same outputs on scenes of another batch size than the one it was traced on.

    python_policy_test.py DUMP_SCENES GRAPHPROX SOURCE_DIR
"""

import json
import os
import subprocess
import sys
import tempfile

import torch

dump_scenes, graphprox, source = sys.argv[1:4]
sys.path.insert(0, os.path.join(source, "deploy", "python"))
from load_policy import GraphProxNet, Policy, PolicyFileError, load_policy  # noqa: E402

STEPS = "0,12,25,40,55"
POLICIES = ["warehouse40-30-graphprox-parked", "warehouse40-30-mappo-parked",
            "warehouse40-30-graphprox"]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def scenes_of(name):
    folder = os.path.join(source, "policies", name)
    out = subprocess.run([dump_scenes, "--config", os.path.join(folder, "config.textproto"),
                          "--policy", os.path.join(folder, "policy.pt"), "--steps", STEPS],
                         check=True, capture_output=True, text=True).stdout
    return folder, json.loads(out)


def compare_scenes(name):
    folder, dump = scenes_of(name)
    policy = Policy.load(os.path.join(folder, "policy.pt"))
    check(policy.mode == "sample" and policy.temperature == 1.0,
          "%s: the file records sample at temperature 1 (got %s %s)" %
          (name, policy.mode, policy.temperature))
    feats = policy.featuriser(dump["map"])
    arrived_seen = 0
    for scene in dump["scenes"]:
        where = "%s step %d" % (name, scene["step"])
        positions = [tuple(p) for p in scene["positions"]]
        goals = [tuple(g) for g in scene["goals"]]
        done = [bool(d) for d in scene["done"]]
        arrived_seen += sum(done)
        inputs = feats.inputs(positions, goals, done)
        n = len(positions)
        check(torch.equal(inputs["node"].flatten(), torch.tensor(scene["node"])),
              where + ": node features equal")
        check(torch.equal(inputs["robot"].flatten(), torch.tensor(scene["robot"])),
              where + ": robot features equal")
        check(inputs["robot_cell"].flatten().tolist() == [int(c) for c in scene["robot_cell"]],
              where + ": robot cells equal")
        check(inputs["action_mask"].flatten().tolist() == [int(m) for m in scene["action_mask"]],
              where + ": action masks equal")
        logits, _ = policy.logits(dump["map"], positions, goals, done)
        cpp = torch.tensor(scene["logits"]).view(n, 5)
        legal = inputs["action_mask"][0] == 1
        diff = (logits[legal] - cpp[legal]).abs().max().item()
        check(diff < 1e-4, where + ": logits agree (max |diff| %.3g)" % diff)
        actions = policy.act(dump["map"], positions, goals, done, mode="argmax")
        check(actions == [int(a) for a in scene["actions"]],
              where + ": argmax actions equal the C++ controller's")
        # By default a robot on its goal is done, as in the simulator.
        check(policy.act(dump["map"], positions, goals, mode="argmax") == actions,
              where + ": default done flags give the same actions")
    check(0 < arrived_seen < n * len(dump["scenes"]), name + ": scenes with arrived robots")
    return dump


def check_exports(dump):
    folder = os.path.join(source, "policies", "warehouse40-30-graphprox-parked")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "p.pt")
        subprocess.run([graphprox, "export", "--config", os.path.join(folder, "config.textproto"),
                        "--from", os.path.join(folder, "policy.pt"), "--out", out],
                       check=True, capture_output=True)
        state = torch.load(os.path.join(tmp, "p.state_dict.pt"), weights_only=True)
        check(isinstance(state, dict) and all(torch.is_tensor(t) for t in state.values()),
              "p.state_dict.pt loads with torch.load(weights_only=True) (torch %s)" %
              torch.__version__)
        with open(os.path.join(tmp, "p.json")) as f:
            meta = json.load(f)
        check(meta["kind"] == "graphprox" and meta["decoding"]["mode"] == "sample" and
              len(meta["feature_layout"]["node_channels"]) == 13 and
              meta["model"]["features"]["route_around_parked"] is True,
              "p.json: kind, decoding, feature layout and features")
        whole = torch.load(out, weights_only=True)
        check(whole["format"] == "graphprox-policy" and whole["decoding"]["mode"] == "sample" and
              float(whole["decoding"]["temperature"]) == 1.0,
              "the policy file itself loads with torch.load(weights_only=True)")
        net, info = load_policy(out)
        plain, _ = load_policy(os.path.join(tmp, "p.json"))
        scene = dump["scenes"][-1]
        policy = Policy(net, info)
        inputs = policy.featuriser(dump["map"]).inputs(
            [tuple(p) for p in scene["positions"]], [tuple(g) for g in scene["goals"]],
            scene["done"])
        with torch.no_grad():
            a, b = net(inputs), plain(inputs)
        check(torch.equal(a[0], b[0]) and torch.equal(a[1], b[1]),
              "the state dict + metadata rebuild the policy file's network exactly")

        script = os.path.join(tmp, "p.ts")
        subprocess.run([sys.executable, os.path.join(source, "deploy", "python", "load_policy.py"),
                        out, "--torchscript", script], check=True, capture_output=True)
        ts = torch.jit.load(script)
        with torch.no_grad():
            c = ts(inputs["node"], inputs["free_mask"], inputs["robot"], inputs["robot_cell"],
                   inputs["action_mask"])
        d = max((a[0] - c[0]).abs().max().item(), (a[1] - c[1]).abs().max().item())
        check(d < 1e-4, "TorchScript runs a scene of 1 x 30 robots (traced on 2) like the "
              "network (max |diff| %.3g)" % d)


def check_refusals():
    try:
        GraphProxNet({"intent_rounds": 1}, 15)
        refused = ""
    except PolicyFileError as e:
        refused = str(e)
    check("intent_rounds 1" in refused, "a network with intent exchange is refused by name")


torch.set_num_threads(1)
check_refusals()
dumps = {name: compare_scenes(name) for name in POLICIES}
check_exports(dumps["warehouse40-30-graphprox-parked"])
print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
