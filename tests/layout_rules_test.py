#!/usr/bin/python3
"""The layout rules of the source tree: which folder may include which, and
which CMake target may reach which through its link dependencies.

Usage: layout_rules_test.py SOURCE_DIR BUILD_DIR CMAKE
The link graph comes from `CMAKE --graphviz` run on the configured BUILD_DIR
(it re-reads the cache; nothing is built). Exits 1 naming every broken rule.
"""

import os
import re
import subprocess
import sys
import tempfile

# No file under FOLDER includes a header whose path starts with PREFIX.
INCLUDE_RULES = [
    ("cli/", "actor/"),
    ("cli/", "learner/"),
    ("cli/", "bench/"),
    ("actor/", "learner/"),
    ("learner/", "actor/"),
]

# Target FROM does not reach target TO through its link dependencies
# (direct or transitive; TO may be an imported target such as CycloneDDS::ddsc).
LINK_RULES = [
    ("graphprox_cli", "graphprox_actor"),
    ("graphprox_cli", "graphprox_learner"),
    ("graphprox_cli", "graphprox_bench"),
    ("graphprox_actor", "graphprox_learner"),
    ("graphprox_learner", "graphprox_actor"),
]

SOURCE_SUFFIXES = (".cc", ".h")
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
NODE = re.compile(r'^\s*"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"')
EDGE = re.compile(r'^\s*"(node\d+)"\s*->\s*"(node\d+)"')


def include_violations(source_dir):
    broken = []
    for folder, prefix in INCLUDE_RULES:
        root = os.path.join(source_dir, folder)
        for dirpath, _, files in os.walk(root):
            for name in sorted(files):
                if not name.endswith(SOURCE_SUFFIXES):
                    continue
                path = os.path.join(dirpath, name)
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if m and m.group(1).startswith(prefix):
                            rel = os.path.relpath(path, source_dir)
                            broken.append(f'{rel}:{number} includes "{m.group(1)}" '
                                          f"(rule: nothing under {folder} includes {prefix})")
    return broken


def link_graph(build_dir, cmake):
    """{target: set of targets it links directly} from cmake --graphviz."""
    with tempfile.TemporaryDirectory() as tmp:
        dot = os.path.join(tmp, "targets.dot")
        subprocess.run([cmake, "--graphviz=" + dot, build_dir], check=True,
                       stdout=subprocess.DEVNULL)
        with open(dot, encoding="utf-8") as f:
            lines = f.readlines()
    names, edges = {}, []
    for line in lines:
        if m := NODE.match(line):
            names[m.group(1)] = m.group(2)
        elif m := EDGE.match(line):
            edges.append((m.group(1), m.group(2)))
    if not edges:
        sys.exit(f"no link dependencies in the output of {cmake} --graphviz on {build_dir}")
    graph = {name: set() for name in names.values()}
    for a, b in edges:
        graph[names[a]].add(names[b])
    return graph


def path_between(graph, start, goal):
    """The first link path start -> ... -> goal found, or None."""
    parent = {start: None}
    queue = [start]
    while queue:
        node = queue.pop(0)
        if node == goal:
            path = []
            while node is not None:
                path.append(node)
                node = parent[node]
            return path[::-1]
        for nxt in sorted(graph.get(node, ())):
            if nxt not in parent:
                parent[nxt] = node
                queue.append(nxt)
    return None


def link_violations(graph):
    broken = []
    for source, target in LINK_RULES:
        if source not in graph:
            broken.append(f"{source}: no such target in the link graph (rule {source} -/-> {target})")
            continue
        path = path_between(graph, source, target)
        if path:
            broken.append(f"{source} reaches {target}: {' -> '.join(path)}")
    return broken


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    source_dir, build_dir, cmake = sys.argv[1:]
    broken = include_violations(source_dir) + link_violations(link_graph(build_dir, cmake))
    for b in broken:
        print("layout rule broken: " + b)
    if broken:
        return 1
    print(f"{len(INCLUDE_RULES)} include rules and {len(LINK_RULES)} link rules hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
