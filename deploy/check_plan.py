#!/usr/bin/env python3
"""Independent checker of `graphprox plan` output (the plan JSON of
common/planners/plan.h), standard library only; shares no code with the tool.

It reads the plan JSON and the map (--map FILE, else the "grid" rows the JSON
carries for generated floors, else the file the JSON's "map" names), checks
every path against the simulator's rules (start cell, one free 4-neighbour or
a wait per step, no two robots on one cell, no swaps; under the "stay" goal
rule a robot on its goal is done and stays, under "standard" it may leave
again and its arrival is its last), recomputes arrivals, steps, makespan, sum of costs and the
other metrics from the paths and the step limit alone, and compares them with
what the JSON says (and, with --eval, with `graphprox eval --episodes 1
--json` on the same instance and seed).

  check_plan.py PLAN.json [--map FILE] [--max-steps N] [--eval EVAL.json] [--json]

Exit 0 when everything agrees, 1 when a rule is broken or a number differs
(each problem on stderr), 2 when a file cannot be read.
"""

import argparse
import json
import os
import sys

FREE = set(".GS")
BLOCKED = set("@OTW")


class InputProblem(Exception):
    pass


def read_movingai(path):
    """Rows of a MovingAI octile map: a list of strings, True where free."""
    try:
        with open(path, encoding="ascii") as f:
            lines = f.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise InputProblem(f"{path}: cannot read map: {e}")
    header = {}
    i = 0
    while i < len(lines) and lines[i].strip() != "map":
        parts = lines[i].split()
        if len(parts) == 2:
            header[parts[0]] = parts[1]
        i += 1
    if i == len(lines) or header.get("type") != "octile":
        raise InputProblem(f"{path}: not a MovingAI octile map")
    try:
        height, width = int(header["height"]), int(header["width"])
    except (KeyError, ValueError):
        raise InputProblem(f"{path}: height/width missing from the header")
    rows = lines[i + 1:i + 1 + height]
    return grid_from_rows(rows, width, height, path)


def grid_from_rows(rows, width, height, where):
    if len(rows) != height:
        raise InputProblem(f"{where}: {len(rows)} rows, expected {height}")
    grid = []
    for y, row in enumerate(rows):
        if len(row) != width:
            raise InputProblem(f"{where}: row {y} has {len(row)} cells, expected {width}")
        bad = set(row) - FREE - BLOCKED
        if bad:
            raise InputProblem(f"{where}: row {y}: unknown map characters {sorted(bad)}")
        grid.append([c in FREE for c in row])
    return grid


def load_map(plan, plan_path, map_arg):
    if map_arg:
        return read_movingai(map_arg)
    if "grid" in plan:
        w, h = plan["map_size"]
        return grid_from_rows(plan["grid"], w, h, f"{plan_path}: grid")
    name = plan.get("map", "")
    for candidate in (name, os.path.join(os.path.dirname(plan_path), name)):
        if candidate and os.path.isfile(candidate):
            return read_movingai(candidate)
    raise InputProblem(f"{plan_path}: map '{name}' is not a file here; give --map FILE")


def cell(c):
    return f"({c[0]},{c[1]})"


def check(plan, grid, max_steps):
    """Returns (metrics, problems): the recomputed numbers and every rule broken."""
    goal_rule = plan.get("goal_rule", "stay")
    problems = []
    height, width = len(grid), len(grid[0]) if grid else 0
    agents = plan["agents"]
    n = len(agents)
    paths, starts, goals = [], [], []
    for i, a in enumerate(agents):
        start, goal = tuple(a["start"]), tuple(a["goal"])
        path = [tuple(c) for c in a["path"]]
        starts.append(start)
        goals.append(goal)
        paths.append(path)
        if not path:
            problems.append(f"robot {i}: empty path")
            continue
        for t, (x, y) in enumerate(path):
            if not (0 <= x < width and 0 <= y < height) or not grid[y][x]:
                problems.append(f"robot {i} at t={t}: {cell((x, y))} is off the map or an obstacle")
        if path[0] != start:
            problems.append(f"robot {i}: path starts on {cell(path[0])}, its start is {cell(start)}")
        for t in range(1, len(path)):
            (x0, y0), (x1, y1) = path[t - 1], path[t]
            if abs(x0 - x1) + abs(y0 - y1) > 1:
                problems.append(f"robot {i} at t={t - 1}->{t}: jumps {cell(path[t - 1])} -> {cell(path[t])}")
    for name, cells in (("start", starts), ("goal", goals)):
        if len(set(cells)) != n:
            problems.append(f"two robots share a {name}")
    if any(not p for p in paths):
        return None, problems

    # Goal rule "stay": the first time a robot stands on its goal it is done.
    # "standard": it may leave again; its arrival is the last, where its path
    # ends (it stays on its goal after that).
    arrival = []
    for i, path in enumerate(paths):
        if goal_rule == "standard":
            arrival.append(len(path) - 1 if path[-1] == goals[i] else None)
            continue
        first = next((t for t, c in enumerate(path) if c == goals[i]), None)
        if first is not None and first != len(path) - 1:
            problems.append(f"robot {i}: reaches its goal at t={first} but its path goes on to "
                            f"t={len(path) - 1} (a robot on its goal is done and stays)")
        arrival.append(first)

    horizon = max(len(p) for p in paths) - 1
    at = lambda i, t: paths[i][min(t, len(paths[i]) - 1)]
    for t in range(horizon + 1):
        seen = {}
        for i in range(n):
            c = at(i, t)
            if c in seen:
                problems.append(f"robots {seen[c]} and {i} are both on {cell(c)} at t={t}")
            seen[c] = i
        if t < horizon:
            now = {at(i, t): i for i in range(n)}
            for i in range(n):
                u, v = at(i, t), at(i, t + 1)
                j = now.get(v)
                if u != v and j is not None and j > i and at(j, t + 1) == u:
                    problems.append(f"robots {i} and {j} swap {cell(u)} <-> {cell(v)} at t={t}->{t + 1}")

    # Steps simulated: the episode ends when every robot arrived, else at max_steps.
    if any(a is None for a in arrival):
        steps = max_steps
        for i, a in enumerate(arrival):
            if a is None and len(paths[i]) - 1 != max_steps:
                problems.append(f"robot {i} never arrived, so its path must cover all {max_steps} "
                                f"steps; it has {len(paths[i]) - 1}")
    else:
        steps = max(arrival)
        if steps > max_steps:
            problems.append(f"the last robot arrives at t={steps}, after the step limit {max_steps}")

    arrived = sum(a is not None for a in arrival)
    moves = sum(sum(p[t] != p[t - 1] for t in range(1, len(p)))
                for p, a in zip(paths, arrival) if a is not None)
    metrics = {
        "robots": n,
        "arrived": arrived,
        "steps": steps,
        "makespan": max_steps if arrived < n else max(arrival, default=0),
        "sum_of_costs": sum(max_steps if a is None else a for a in arrival),
        "moves_of_arrived": moves,
        "success_rate": 100.0 * arrived / n if n else 0.0,
        "all_success_rate": 100.0 if arrived == n else 0.0,
        "avg_path_length": moves / arrived if arrived else None,
        "arrival": arrival,
    }
    return metrics, problems


def compare(metrics, plan, eval_json, problems):
    """Appends every number the JSON files state that the paths do not give."""
    def differ(what, stated, computed):
        problems.append(f"{what}: the file says {stated}, the paths give {computed}")

    if "max_steps" in plan:
        for key in ("steps",):
            if plan.get(key) != metrics[key]:
                differ(key, plan.get(key), metrics[key])
        if plan.get("finished") != (metrics["arrived"] == metrics["robots"]):
            differ("finished", plan.get("finished"), metrics["arrived"] == metrics["robots"])
        stated = plan.get("metrics", {})
        for key in ("robots", "arrived", "makespan", "sum_of_costs", "moves_of_arrived"):
            if stated.get(key) != metrics[key]:
                differ(f"metrics.{key}", stated.get(key), metrics[key])
        for i, a in enumerate(plan["agents"]):
            if a.get("arrival") != metrics["arrival"][i]:
                differ(f"robot {i} arrival", a.get("arrival"), metrics["arrival"][i])
    if eval_json is not None:
        method = plan.get("method")
        m = eval_json.get("methods", {}).get(method)
        if m is None:
            problems.append(f"--eval: no method '{method}' in the eval JSON")
            return
        if m.get("episodes") != 1:
            problems.append(f"--eval: the eval JSON has {m.get('episodes')} episodes, need 1")
        for key in ("success_rate", "all_success_rate", "makespan", "sum_of_costs",
                    "avg_path_length"):
            stated, computed = m[key]["mean"], metrics[key]
            same = (stated is None and computed is None) or (
                stated is not None and computed is not None and abs(stated - computed) <= 1e-9 * max(1, abs(computed)))
            if not same:
                problems.append(f"eval {method} {key}: eval says {stated}, the paths give {computed}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("plan", help="plan JSON written by `graphprox plan`")
    ap.add_argument("--map", help="MovingAI .map file (default: the JSON's grid or map)")
    ap.add_argument("--max-steps", type=int,
                    help="step limit, for version 1 files that do not record it")
    ap.add_argument("--eval", help="`graphprox eval --episodes 1 --json` output to compare with")
    ap.add_argument("--json", action="store_true", help="print the recomputed metrics as JSON")
    args = ap.parse_args()
    try:
        try:
            with open(args.plan, encoding="utf-8") as f:
                plan = json.load(f)
        except (OSError, ValueError) as e:
            raise InputProblem(f"{args.plan}: cannot read plan JSON: {e}")
        if not isinstance(plan, dict) or not isinstance(plan.get("agents"), list):
            raise InputProblem(f"{args.plan}: no \"agents\" array")
        max_steps = plan.get("max_steps", args.max_steps)
        if max_steps is None:
            raise InputProblem(f"{args.plan}: a version 1 plan does not record its step limit; "
                               "give --max-steps N")
        if plan.get("goal_rule", "stay") not in ("stay", "standard"):
            raise InputProblem(f"{args.plan}: goal_rule '{plan['goal_rule']}' is neither "
                               "'stay' nor 'standard'")
        grid = load_map(plan, args.plan, args.map)
        eval_json = None
        if args.eval:
            try:
                with open(args.eval, encoding="utf-8") as f:
                    eval_json = json.load(f)
            except (OSError, ValueError) as e:
                raise InputProblem(f"{args.eval}: cannot read eval JSON: {e}")
    except (InputProblem, KeyError, TypeError, ValueError) as e:
        print(f"check_plan: {e}", file=sys.stderr)
        return 2

    metrics, problems = check(plan, grid, max_steps)
    if metrics is not None:
        compare(metrics, plan, eval_json, problems)
    for p in problems[:20]:
        print(f"check_plan: {p}", file=sys.stderr)
    if len(problems) > 20:
        print(f"check_plan: ... and {len(problems) - 20} more", file=sys.stderr)
    if metrics is None:
        return 1
    if args.json:
        print(json.dumps({k: v for k, v in metrics.items() if k != "arrival"}, sort_keys=True))
    else:
        print(f"{plan.get('method')}: {metrics['arrived']}/{metrics['robots']} arrived, "
              f"makespan {metrics['makespan']}, sum of costs {metrics['sum_of_costs']}, "
              f"{metrics['steps']} of {max_steps} steps: "
              + ("ok" if not problems else f"{len(problems)} problems"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
