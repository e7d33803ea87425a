#!/usr/bin/env python3
"""The crate's module import graph: refuses a circle, and a layer that uses one below it.

Each file of src/ (less src/bin) is a module; an edge a -> b is a path that
names b from a's file: `crate::b::…`, `super::…`, or `child::…` for a module
declared in a. A file's unit tests (its closing `#[cfg(test)] mod`) are left
out, as the compiler leaves them out of the library. The layers are
the folders of src/ in the order of LAYERS: a module may use its own layer
and the ones before it. Exit status 1 with the offending edges or circles;
`--dot` prints the graph for Graphviz.

cargo-modules (`cargo modules dependencies --lib --acyclic`) draws the same
graph from the compiler's view; this script needs no build, so `make lint`
runs it.
"""
import re
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
LAYERS = ["core", "geometry2d", "numerics", "physics", "simulation", "observables", "scene", "output", "fmi"]
PATH = re.compile(r"\b(crate|super)((?:::[a-z_][a-z0-9_]*)+)")


def module_of(path):
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "mod":
        parts.pop()
    return tuple(parts)


def modules():
    found = {}
    for path in sorted(SRC.rglob("*.rs")):
        rel = path.relative_to(SRC)
        if rel.parts[0] == "bin" or rel == Path("lib.rs"):
            continue
        found[module_of(path)] = path
    return found


def resolve(names, known):
    """The longest prefix of `names` that is a module."""
    for n in range(len(names), 0, -1):
        if tuple(names[:n]) in known:
            return tuple(names[:n])
    return None


def edges(known):
    graph = {m: set() for m in known}
    for module, path in known.items():
        text = path.read_text()
        text = re.sub(r"//[^\n]*", "", text)  # comments and doc links are not imports
        text = re.split(r"#\[cfg\(test\)\]\s*(?:pub(?:\([^)]*\))?\s+)?mod\s", text)[0]
        is_dir = path.name == "mod.rs"
        for root, rest in PATH.findall(text):
            names = [n for n in rest.split("::") if n]
            if root == "crate":
                base = []
            else:
                # `super` from a.rs is a's parent; from a/mod.rs, a's parent too.
                base = list(module[:-1])
                while names and names[0] == "super":
                    base = base[:-1]
                    names = names[1:]
            target = resolve(base + names, known)
            if target and target != module:
                graph[module].add(target)
        # `child::item` for a child module declared here
        declared = re.findall(r"^\s*(?:pub\s+)?mod\s+([a-z_][a-z0-9_]*)\s*;", text, re.M)
        if not is_dir and declared:
            continue  # a.rs declaring children of its own is not used in this crate
        for child in declared:
            if re.search(rf"(?<![:\w]){child}::", text):
                graph[module].add(module + (child,))
    return graph


def cycles(graph):
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    sys.setrecursionlimit(10_000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def name(module):
    return "::".join(module) or "crate"


def main():
    known = modules()
    graph = edges(known)
    if "--dot" in sys.argv:
        print("digraph modules {")
        for a in sorted(graph):
            for b in sorted(graph[a]):
                print(f'  "{name(a)}" -> "{name(b)}";')
        print("}")
        return 0
    problems = []
    for component in cycles(graph):
        members = set(component)
        inner = [f"{name(a)} -> {name(b)}" for a in component for b in sorted(graph[a]) if b in members]
        problems.append("circle: " + ", ".join(inner))
    for a in sorted(graph):
        for b in sorted(graph[a]):
            la, lb = LAYERS.index(a[0]), LAYERS.index(b[0])
            if lb > la:
                problems.append(f"layer: {name(a)} ({a[0]}) uses {name(b)} ({b[0]}), a layer above it")
    if problems:
        print("\n".join(problems))
        return 1
    print(f"{len(known)} modules, {sum(len(v) for v in graph.values())} edges: no circle, layers in order")
    return 0


if __name__ == "__main__":
    sys.exit(main())
