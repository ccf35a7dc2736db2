#!/usr/bin/python3
"""Decide whether a trained stage replaces the default policy (issue 18).

    /usr/bin/python3 tools/validate_stage.py CANDIDATE.pt [--default P.pt]
        [--out DIR] [--graphprox build/bin/graphprox]
    /usr/bin/python3 tools/validate_stage.py --self-test

Runs `graphprox eval --method graphprox` (the policy's own decoding) for the
candidate and for the default on the validation floors below, writes each
run's JSON to DIR (default: a temporary folder), prints one table row per
floor, and exits 0 when the candidate passes the rule, 1 when it does not,
2 on bad input or a failed evaluation.

The rule (fixed before the tenth stage was measured, results/NOTES.md "The
validation rule"): on every floor the candidate's success may be below the
default's by at most twice the standard error of the difference,
sqrt(s1^2 + s2^2) / sqrt(episodes) from the two runs' per-episode standard
deviations; and over the warehouse floors together, at least as many
episodes end with every robot home. The seeds are fixed here, never chosen
after seeing results, and none of the floors is a training or results floor.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (config under configs/validation, seed, episodes, counts towards all home)
FLOORS = [
    ("maze32-40", 101, 100, False),
    ("warehouse48-120", 101, 20, True),
    ("warehouse48-120", 202, 20, True),
    ("warehouse128-64-300", 101, 20, True),
]


def evaluate(binary, policy, floor, seed, episodes, out):
    config = os.path.join(REPO, "configs", "validation", floor + ".textproto")
    cmd = [binary, "eval", "--method", "graphprox", "--config", config,
           "--episodes", str(episodes), "--seed", str(seed),
           "--policy", "graphprox=" + policy, "--quiet", "--json", out]
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise RuntimeError("%s failed (exit %d): %s" % (" ".join(cmd), done.returncode,
                                                        done.stderr.strip()))
    with open(out) as f:
        m = json.load(f)["methods"]["graphprox"]
    return {"success": m["success_rate"]["mean"], "success_std": m["success_rate"]["std"],
            "all_home": round(m["all_success_rate"]["mean"] * episodes / 100.0),
            "sum_of_costs": m["sum_of_costs"]["mean"], "episodes": episodes}


def judge(rows):
    """rows: [(name, counts_all_home, candidate, default)] -> (passed, reasons)."""
    reasons = []
    for name, _, cand, base in rows:
        n = cand["episodes"]
        margin = 2.0 * math.sqrt(cand["success_std"] ** 2 + base["success_std"] ** 2) / math.sqrt(n)
        if cand["success"] < base["success"] - margin:
            reasons.append("%s: success %.1f%% is below the default's %.1f%% by more than %.2f "
                           "points" % (name, cand["success"], base["success"], margin))
    cand_home = sum(c["all_home"] for _, counts, c, _ in rows if counts)
    base_home = sum(b["all_home"] for _, counts, _, b in rows if counts)
    if cand_home < base_home:
        reasons.append("warehouses: every robot home in %d episodes, the default %d"
                       % (cand_home, base_home))
    return not reasons, reasons


def self_test():
    def run(success, std, home, n=20):
        return {"success": success, "success_std": std, "all_home": home, "sum_of_costs": 0,
                "episodes": n}
    ok, _ = judge([("a", True, run(99.0, 2.0, 5), run(99.5, 2.0, 5))])
    assert ok, "a loss within two standard errors passes"
    ok, why = judge([("a", True, run(97.0, 2.0, 5), run(99.5, 2.0, 5))])
    assert not ok and "below" in why[0], why
    ok, why = judge([("a", True, run(99.9, 0.1, 4), run(99.0, 1.0, 5))])
    assert not ok and "home" in why[0], why
    ok, _ = judge([("m", False, run(20.0, 10.0, 0, 100), run(21.0, 10.0, 3, 100))])
    assert ok, "all home on the maze does not count"
    print("self-test passed")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("candidate", nargs="?", help="the stage's exported policy.pt")
    parser.add_argument("--default", default=os.path.join(REPO, "policies", "graphprox",
                                                          "policy.pt"))
    parser.add_argument("--out", help="folder for the runs' JSON (default: a temporary one)")
    parser.add_argument("--graphprox", default=os.path.join(REPO, "build", "bin", "graphprox"))
    parser.add_argument("--self-test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        self_test()
        return 0
    if not args.candidate:
        parser.error("a candidate policy is needed")
    for label, path in (("candidate", args.candidate), ("--default", args.default),
                        ("--graphprox", args.graphprox)):
        if not os.path.isfile(path):
            print("validate_stage: %s %s: no such file" % (label, path), file=sys.stderr)
            return 2
    out = args.out or tempfile.mkdtemp(prefix="validate-stage-")
    os.makedirs(out, exist_ok=True)
    rows = []
    try:
        for floor, seed, episodes, counts in FLOORS:
            name = "%s seed %d" % (floor, seed)
            runs = [evaluate(args.graphprox, policy, floor, seed, episodes,
                             os.path.join(out, "%s-%d-%s.json" % (floor, seed, who)))
                    for who, policy in (("candidate", args.candidate), ("default", args.default))]
            rows.append((name, counts, runs[0], runs[1]))
    except (RuntimeError, OSError, KeyError, ValueError) as e:
        print("validate_stage: %s" % e, file=sys.stderr)
        return 2
    print("| floor (episodes) | success % | all home | sum of costs |")
    print("| --- | --- | --- | --- |")
    for name, _, c, b in rows:
        print("| %s (%d) | %.1f ± %.1f / %.1f ± %.1f | %d / %d | %.0f / %.0f |"
              % (name, c["episodes"], c["success"], c["success_std"], b["success"],
                 b["success_std"], c["all_home"], b["all_home"], c["sum_of_costs"],
                 b["sum_of_costs"]))
    print("(candidate / default; runs in %s)" % out)
    passed, reasons = judge(rows)
    for r in reasons:
        print("fails: " + r)
    print("passes the validation rule" if passed else "does not pass the validation rule")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
