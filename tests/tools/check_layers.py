#!/usr/bin/python3
"""Checks the engine's layering: every #include of an h2vtol header from engine/ or models/
points down (or within its own layer), and no two files include each other through a cycle.

Layers, bottom to top (engine/CMakeLists.txt has one target per folder):
  numerics < models < uq < study < evaluation < exec < io < report < mpi < cli, python (the module)
A file in layer L may include "h2vtol/<layer M>/..." only for M <= L; models/ may include
numerics/ and models/ only. Also checks that engine/evaluation (the per-sample kernels, criteria and
analyses) includes no io or report header, and prints every violation.

  /usr/bin/python3 tests/tools/check_layers.py [SOURCE_DIR]
"""
import os
import re
import sys

ORDER = ["numerics", "models", "uq", "study", "evaluation", "exec", "io", "report", "mpi", "cli", "python"]
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)


def layer_of_path(rel):
    parts = rel.split(os.sep)
    if parts[0] == "models":
        return "numerics" if len(parts) > 1 and parts[1] == "numerics" else "models"
    if parts[0] == "engine" and len(parts) > 1 and parts[1] in ORDER:
        return parts[1]
    return None


def layer_of_include(inc):
    m = re.match(r"h2vtol/(numerics|models)/", inc)
    if m:
        return m.group(1)
    m = re.match(r"h2vtol/engine/(\w+)/", inc)
    if m:
        return m.group(1)
    return None


def main(root):
    problems = []
    graph = {}
    headers = {}
    files = []
    for top in ("models", "engine"):
        for d, _, names in os.walk(os.path.join(root, top)):
            for n in names:
                if n.endswith((".hpp", ".cpp")):
                    files.append(os.path.relpath(os.path.join(d, n), root))
    for rel in files:
        m = re.search(r"include/(h2vtol/.+\.hpp)$", rel)
        if m:
            headers[m.group(1)] = rel
    for rel in sorted(files):
        layer = layer_of_path(rel)
        if layer is None:
            problems.append(f"{rel}: not in a known layer folder")
            continue
        text = open(os.path.join(root, rel)).read()
        graph[rel] = []
        for inc in INCLUDE.findall(text):
            target_layer = layer_of_include(inc)
            if inc.startswith("h2vtol/") and target_layer is None:
                problems.append(f"{rel}: includes {inc}, which names no layer")
                continue
            if target_layer is not None:
                if target_layer not in ORDER:
                    problems.append(f"{rel}: includes {inc} from unknown layer {target_layer}")
                elif ORDER.index(target_layer) > ORDER.index(layer):
                    problems.append(f"{rel} ({layer}): upward include of {inc} ({target_layer})")
                if inc in headers:
                    graph[rel].append(headers[inc])
                else:
                    problems.append(f"{rel}: includes {inc}, which does not exist")
            else:  # a private header next to the source
                local = os.path.normpath(os.path.join(os.path.dirname(rel), inc))
                if local in graph or os.path.exists(os.path.join(root, local)):
                    graph[rel].append(local)
    # Cycles among the files (depth-first search).
    state = {}

    def visit(node, stack):
        state[node] = 1
        stack.append(node)
        for nxt in graph.get(node, []):
            if state.get(nxt) == 1:
                problems.append("include cycle: " + " -> ".join(stack[stack.index(nxt):] + [nxt]))
            elif state.get(nxt) is None:
                visit(nxt, stack)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if state.get(node) is None:
            visit(node, [])
    for p in problems:
        print(p)
    print(f"{len(graph)} files checked, {len(problems)} layering problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else
                  os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))))
