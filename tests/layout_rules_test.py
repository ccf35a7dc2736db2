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
    # The offline paths (config, evaluation, learned methods) without DDS.
    ("graphprox_transport_settings", "CycloneDDS::ddsc"),
    ("graphprox_config", "CycloneDDS::ddsc"),
    ("graphprox_eval", "CycloneDDS::ddsc"),
    ("graphprox_policy", "CycloneDDS::ddsc"),
]
# Targets only a LibTorch build has (-DGRAPHPROX_WITH_TORCH=OFF leaves them out).
TORCH_ONLY_TARGETS = {"graphprox_model", "graphprox_policy"}

# The commands whose object files, with every object of their own library
# they call into, use no symbol of Cyclone DDS (dds_*, ddsi_*, ddsrt_*) nor
# of graphprox_transport: the library's other commands (monitor, train) may.
# (library target, its folder in the build tree, the sources.)
OBJECT_RULES = [
    ("graphprox_cli", "cli", ["eval_command.cc", "plan_command.cc", "render_command.cc"]),
]
DDS_SYMBOL = re.compile(r"^(dds_|ddsi_|ddsrt_)")
TRANSPORT_LIBRARY = os.path.join("common", "transport", "libgraphprox_transport.a")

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
        if source not in graph and source in TORCH_ONLY_TARGETS:
            continue
        if source not in graph:
            broken.append(f"{source}: no such target in the link graph (rule {source} -/-> {target})")
            continue
        path = path_between(graph, source, target)
        if path:
            broken.append(f"{source} reaches {target}: {' -> '.join(path)}")
    return broken


def symbols(path, which):
    """External symbols of an object or archive: which is "defined" or "undefined"."""
    flag = "--defined-only" if which == "defined" else "--undefined-only"
    out = subprocess.run(["nm", "-g", "-P", flag, path], check=True, capture_output=True,
                         text=True).stdout
    names = set()
    for line in out.splitlines():
        parts = line.split()
        if not parts or line.endswith(":"):
            continue
        if which == "defined" and (len(parts) < 2 or parts[1] in ("U", "w", "v")):
            continue
        names.add(parts[0])
    return names


def object_violations(build_dir):
    broken = []
    transport = os.path.join(build_dir, TRANSPORT_LIBRARY)
    if not os.path.exists(transport):
        return [f"{TRANSPORT_LIBRARY} is not built (build the tree before this test)"]
    transport_symbols = symbols(transport, "defined")
    for target, folder, sources in OBJECT_RULES:
        objects_dir = os.path.join(build_dir, folder, "CMakeFiles", target + ".dir")
        objects = {n[:-2]: os.path.join(objects_dir, n) for n in os.listdir(objects_dir)
                   if n.endswith(".cc.o")} if os.path.isdir(objects_dir) else {}
        defined = {src: symbols(path, "defined") for src, path in objects.items()}
        for source in sources:
            if source not in objects:
                broken.append(f"{folder}/{source}: no object in {objects_dir}")
                continue
            # The source's object and every object of the library it calls into.
            reached, queue = {source}, [source]
            while queue:
                needs = symbols(objects[queue.pop()], "undefined")
                for other, syms in defined.items():
                    if other not in reached and needs & syms:
                        reached.add(other)
                        queue.append(other)
            for obj in sorted(reached):
                needs = symbols(objects[obj], "undefined")
                bad = sorted(s for s in needs if DDS_SYMBOL.match(s) or s in transport_symbols)
                if bad:
                    via = "" if obj == source else f" (through {folder}/{obj})"
                    broken.append(f"{folder}/{source}{via} uses DDS: {', '.join(bad[:3])}")
    return broken


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    source_dir, build_dir, cmake = sys.argv[1:]
    broken = (include_violations(source_dir) + link_violations(link_graph(build_dir, cmake)) +
              object_violations(build_dir))
    for b in broken:
        print("layout rule broken: " + b)
    if broken:
        return 1
    print(f"{len(INCLUDE_RULES)} include rules, {len(LINK_RULES)} link rules and "
          f"{sum(len(s) for _, _, s in OBJECT_RULES)} object rules hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
