#!/usr/bin/env python3
"""Checks that engine/'s folders form layers (DESIGN.md, Architecture: "Arrows point down only").

Every file under engine/include/mcb/ and engine/src/ belongs to a folder: its first path
component below include/mcb/ or src/ (core, stats, estimator, runner, gate, plugin), or
robots/<robot> for a robot's code (robots/rail, robots/planar; robots/rail/calib/ is the rail
robot's), or robots for the robot tables (src/robots/registry.cpp). Each #include "..." between
two folders is an edge of the folder graph. The check fails (exit 1, naming the edge or the
cycle) when an edge is not in ALLOWED below, when the graph has a cycle, or when engine code
includes server/ code. Usage: scripts/check-include-layers.py [checkout root]
"""
import pathlib
import re
import sys

# Who may include whom (besides itself). Bottom to top: core, stats, estimator (the
# robot-independent estimator vocabulary), runner, gate; each robot above them; the robot
# tables and the plugin host above the robots. runner never includes a robot.
ROBOT_BASE = {"core", "stats", "estimator", "runner", "gate"}
ALLOWED = {
    "core": set(),
    "stats": {"core"},
    "estimator": {"core", "stats"},
    "runner": {"core", "stats", "estimator"},
    "gate": {"core", "stats", "runner"},
    "report": {"core", "stats", "runner", "gate"},
    "robots/rail": ROBOT_BASE,
    "robots/planar": ROBOT_BASE,
    "robots": ROBOT_BASE | {"robots/rail", "robots/planar"},
    "plugin": ROBOT_BASE | {"robots/rail", "robots/planar", "sdk"},
}
SOURCE_SUFFIXES = {".h", ".hpp", ".cpp", ".cc", ".c"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)


def folder_of(rel: pathlib.PurePosixPath) -> str:
    parts = rel.parts
    if parts[0] == "robots":
        return "robots/" + parts[1] if len(parts) > 2 else "robots"
    return parts[0]


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent)
    engine = root / "engine"
    include_dir, src_dir, server_dir = engine / "include" / "mcb", engine / "src", root / "server"
    problems = []
    edges = {}  # (from, to) -> first "file includes header" seen
    files = 0
    unknown = set()
    for base in (include_dir, src_dir):
        for path in sorted(base.rglob("*")):
            if path.suffix not in SOURCE_SUFFIXES or not path.is_file():
                continue
            files += 1
            rel = path.relative_to(engine)
            src = folder_of(pathlib.PurePosixPath(path.relative_to(base).as_posix()))
            if src not in ALLOWED and src not in unknown:
                unknown.add(src)
                problems.append(f"{rel}: folder {src}/ is not in the layer table (ALLOWED)")
            for inc in INCLUDE.findall(path.read_text(encoding="utf-8")):
                if inc.startswith("mcb/") and (include_dir / inc[4:]).is_file():
                    dst = folder_of(pathlib.PurePosixPath(inc[4:]))
                elif inc.startswith("mcbench/"):
                    dst = "sdk"
                elif (src_dir / inc).is_file():
                    dst = folder_of(pathlib.PurePosixPath(inc))
                elif (server_dir / inc).is_file() or inc.split("/")[0] in ("serve", "server"):
                    problems.append(f"{rel}: includes server code \"{inc}\" (nothing in engine "
                                    "includes server)")
                    continue
                elif inc.startswith("mcb/"):
                    problems.append(f"{rel}: includes \"{inc}\", which is not in engine/include/mcb/")
                    continue
                else:
                    continue  # a system or third-party header
                if dst != src:
                    edges.setdefault((src, dst), f"{rel} includes \"{inc}\"")
    for (src, dst), where in sorted(edges.items()):
        if src in ALLOWED and dst not in ALLOWED[src]:
            problems.append(f"upward edge {src}/ -> {dst}/: {where}")
    # Cycles in the folder graph (independent of the table, in case it is edited wrongly).
    graph = {}
    for src, dst in edges:
        graph.setdefault(src, set()).add(dst)
    state, stack = {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                cycle = stack[stack.index(nxt):] + [nxt]
                problems.append("include cycle: " + " -> ".join(f"{c}/" for c in cycle) + "  (" +
                                "; ".join(edges[(a, b)] for a, b in zip(cycle, cycle[1:])) + ")")
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node)
    if problems:
        print("check-include-layers: FAILED", file=sys.stderr)
        for p in problems:
            print("  " + p, file=sys.stderr)
        return 1
    print(f"check-include-layers: OK ({files} files, {len(edges)} folder edges, no cycle, "
          "no upward edge)")
    for (src, dst) in sorted(edges):
        print(f"  {src}/ -> {dst}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
