#!/usr/bin/env python3
"""The DDS layer's includes point one way (docs/architecture.md): robot/dds/core (the wire, the
entities, the endpoints and the commander) includes neither profile, the situate and ros2
profiles include core and not each other, and nothing under robot/dds reaches the simulator
(robot/sim/) or the task structure (inference/task/task.hpp), directly or through another
header. No include loop between files, nor between folders.

  dds_layers_test.py SOURCE_DIR    exit 1 and each fault on its own line
"""
import os
import re
import sys

root = sys.argv[1]
include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def includes(path):
    """The project headers `path` includes (generated and system headers left out)."""
    full = os.path.join(root, path)
    with open(full, encoding="utf-8") as f:
        return [p for p in include.findall(f.read()) if os.path.isfile(os.path.join(root, p))]


sources = []
for folder, _, names in os.walk(os.path.join(root, "robot")):
    for n in names:
        if n.endswith((".hpp", ".cpp")):
            sources.append(os.path.relpath(os.path.join(folder, n), root))
graph = {}
todo = list(sources)
while todo:
    f = todo.pop()
    if f in graph:
        continue
    graph[f] = includes(f)
    todo.extend(graph[f])

faults = []


def reach(start):
    """Every file `start` includes, directly or through another, each with the path to it."""
    seen = {start: [start]}
    stack = [start]
    while stack:
        f = stack.pop()
        for g in graph[f]:
            if g not in seen:
                seen[g] = seen[f] + [g]
                stack.append(g)
    return seen


def folder(f):
    return os.path.dirname(f)


# Which folder may include which: a folder not listed here may include any of robot/dds.
allowed = {
    "robot/dds/core": {"robot/dds/core"},
    "robot/dds/situate": {"robot/dds/core", "robot/dds/situate"},
    "robot/dds/ros2": {"robot/dds/core", "robot/dds/ros2"},
}
dds_folders = set(allowed)
for f in sorted(sources):
    if not f.startswith("robot/dds/"):
        continue
    if folder(f) not in dds_folders:
        faults.append(f"{f}: robot/dds/ keeps its files in core/, situate/ or ros2/")
        continue
    for g in graph[f]:
        if g.startswith("robot/dds/") and folder(g) not in allowed[folder(f)]:
            faults.append(f"{f} includes {g}: {folder(f)} may not include {folder(g)}")
    for g, path in reach(f).items():
        if g.startswith("robot/sim/") or g == "inference/task/task.hpp":
            faults.append(f"{f} reaches {g}: " + " -> ".join(path))

# Loops: between files, and between folders (a folder includes another when one of its files
# does).
def find_loop(edges):
    state = {}
    for start in sorted(edges):
        if state.get(start):
            continue
        stack = [(start, iter(sorted(edges[start])))]
        path = [start]
        state[start] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                state[node] = 2
                stack.pop()
                path.pop()
            elif state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            elif not state.get(nxt):
                state[nxt] = 1
                stack.append((nxt, iter(sorted(edges.get(nxt, ())))))
                path.append(nxt)
    return None


# Within robot/ (what this test owns; the layers below have their own checks).
mine = {f: {g for g in gs if g.startswith("robot/")} for f, gs in graph.items() if f.startswith("robot/")}
loop = find_loop(mine)
if loop:
    faults.append("include loop between files: " + " -> ".join(loop))
folders = {}
for f, gs in mine.items():
    for g in gs:
        if folder(g) != folder(f):
            folders.setdefault(folder(f), set()).add(folder(g))
loop = find_loop(folders)
if loop:
    faults.append("include loop between folders: " + " -> ".join(loop))

for line in faults:
    print(line)
if not faults:
    n = sum(1 for f in sources if f.startswith("robot/dds/"))
    print(f"robot/: {len(sources)} files, {n} under robot/dds/; no loop, no include up a layer")
sys.exit(1 if faults else 0)
