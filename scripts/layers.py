#!/usr/bin/env python3
"""The library's layering, checked (README, "Layout"):

1. includes: a source file under src/<layer>/ includes project headers of its
   own layer or of the layers below it (DESIGN.md section 8's order), never
   above, and no src/io file includes a src/solver header;
2. calls: among the object files of one layer, the graph "file A calls a
   function defined in file B" (read with nm from the built objects) has no
   circle of two or more files, so each layer is a stack of files that point
   one way. Calls through function-pointer tables (the stepper and load-term
   ops) are not symbol references and are the sanctioned way up.

Usage: scripts/layers.py BUILD_DIR [--layer solver] ; exit 1 on a violation.
"""
import os
import re
import subprocess
import sys

ORDER = ["core", "element", "assembly", "kinematics", "aero", "solver", "io"]
# io sits beside solver (it reads models and writes integrator state through
# public calls only): it may include core, element, assembly, kinematics
BELOW = {name: set(ORDER[:i + 1]) for i, name in enumerate(ORDER)}
BELOW["io"] = {"core", "element", "assembly", "kinematics", "aero", "io"}

here = os.path.dirname(os.path.abspath(__file__))
src = os.path.join(here, "..", "src")


def check_includes():
    bad = []
    inc = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
    for layer in ORDER:
        d = os.path.join(src, layer)
        if not os.path.isdir(d):
            continue
        for f in sorted(os.listdir(d)):
            if not f.endswith((".c", ".h")):
                continue
            with open(os.path.join(d, f)) as fh:
                for ln, line in enumerate(fh, 1):
                    m = inc.match(line)
                    if not m or m.group(1).startswith("flapfe/"):
                        continue
                    target = os.path.normpath(os.path.join(layer, m.group(1)))
                    tl = target.split(os.sep)[0]
                    if tl not in BELOW[layer]:
                        bad.append(f"src/{layer}/{f}:{ln}: includes {target} "
                                   f"(layer {tl} is not below {layer})")
    return bad


def symbols(obj):
    out = subprocess.run(["nm", "--defined-only", "-g", obj], capture_output=True,
                         text=True, check=True).stdout
    defined = {l.split()[-1] for l in out.splitlines() if l.strip()}
    out = subprocess.run(["nm", "-u", obj], capture_output=True, text=True,
                         check=True).stdout
    used = {l.split()[-1] for l in out.splitlines() if l.strip()}
    return defined, used


def cycles(graph):
    """Strongly connected components with more than one node (Tarjan)."""
    index, low, stack, on, comps, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return comps


def check_calls(build, layers):
    objdir = None
    for root, _dirs, files in os.walk(build):
        if root.endswith(os.path.join("flapfe.dir", "src")):
            objdir = root
            break
    if not objdir:
        return [f"no object files of the library under {build}"]
    bad = []
    for layer in layers:
        d = os.path.join(objdir, layer)
        if not os.path.isdir(d):
            continue
        objs = sorted(f for f in os.listdir(d) if f.endswith(".o"))
        syms = {o: symbols(os.path.join(d, o)) for o in objs}
        owner = {}
        for o, (defined, _used) in syms.items():
            for s in defined:
                owner[s] = o
        graph = {o: set() for o in objs}
        for o, (_defined, used) in syms.items():
            for s in used:
                if s in owner and owner[s] != o:
                    graph[o].add(owner[s])
        for comp in cycles(graph):
            names = [c[:-4] for c in comp]
            detail = "; ".join(f"{a[:-4]} -> " + ", ".join(b[:-4] for b in sorted(graph[a])
                                                            if b in comp) for a in comp)
            bad.append(f"src/{layer}: a call circle of {len(comp)} files: {', '.join(names)} "
                       f"({detail})")
    return bad


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    layers = ORDER
    if "--layer" in sys.argv:
        layers = [sys.argv[sys.argv.index("--layer") + 1]]
    bad = check_includes() + check_calls(sys.argv[1], layers)
    for b in bad:
        print(b)
    if not bad:
        print(f"layers: includes point down, no call circle in {', '.join(layers)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
