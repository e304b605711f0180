#!/usr/bin/env python3
"""Fails when an include runs against the layering of docs/architecture.md.

Each folder of src/wflab/ is a layer; a file may include wflab headers only from its own layer
and the layers listed for it below. YAML (yaml-cpp) stops in io/; MPI and pybind11 never appear
below apps/ and python/. Usage: check_layers.py [REPO_ROOT]; exit 1 with one line per violation.
"""
import os
import re
import sys

ALLOWED = {
    "core": set(),
    "solver": {"core"},
    "model": {"core", "solver"},
    "control": {"core", "solver", "model"},
    "io": {"core", "solver", "model", "control", "estimation"},
    "harness": {"core", "solver", "model", "control", "io", "estimation"},
    "sweep": {"core", "solver", "model", "control", "io", "harness", "estimation"},
    "optim": {"core", "solver", "model", "control"},
    "estimation": {"core", "solver", "model"},
}
FOREIGN = {  # library headers and the only layers that may include them
    "yaml-cpp/": {"io"},
    "mpi.h": set(),
    "pybind11/": set(),
    "CLI/": set(),
    "nlopt.h": {"optim"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def violations(root):
    src = os.path.join(root, "src", "wflab")
    out = []
    for layer in sorted(os.listdir(src)):
        folder = os.path.join(src, layer)
        if not os.path.isdir(folder):
            continue
        if layer not in ALLOWED:
            out.append(f"src/wflab/{layer}/: a folder that is not a layer of docs/architecture.md")
            continue
        for name in sorted(os.listdir(folder)):
            if not name.endswith((".hpp", ".cpp")):
                continue
            path = os.path.join(folder, name)
            with open(path, encoding="utf-8") as f:
                for lineno, line in enumerate(f, 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    inc = m.group(1)
                    rel = f"src/wflab/{layer}/{name}:{lineno}"
                    if inc.startswith("wflab/"):
                        target = inc.split("/")[1]
                        if target != layer and target not in ALLOWED[layer]:
                            out.append(f"{rel}: {layer}/ includes {inc} ({layer}/ may include "
                                       f"{', '.join(sorted(ALLOWED[layer])) or 'nothing but core/'})")
                    for prefix, layers in FOREIGN.items():
                        if inc.startswith(prefix) and layer not in layers:
                            out.append(f"{rel}: {layer}/ includes <{inc}> (only {', '.join(sorted(layers)) or 'apps/ and python/'})")
    return out


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
    v = violations(os.path.abspath(root))
    for line in v:
        print(line)
    if v:
        print(f"{len(v)} include(s) against the layering (docs/architecture.md)")
        return 1
    print("layering ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
