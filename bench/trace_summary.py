#!/usr/bin/env python3
"""trace_summary.py TRACE.json: what a CARTPEND_TRACE timeline says.

Per thread: the time inside its outermost spans (busy in a stage) over the
run's wall time; per stage: wall and CPU seconds summed over cases; the CPU
counter's busy fraction of the run's cores, and the machine's (load from the
other users of the machine: a low 'cartpend' with a high 'machine' means the
cores were taken by someone else, not left idle by the pipeline)."""
import json
import sys
from collections import defaultdict


def main(path):
    d = json.load(open(path))
    ev = d["traceEvents"]
    other = d.get("otherData", {})
    names = {e["tid"]: e["args"]["name"] for e in ev if e["ph"] == "M" and e["name"] == "thread_name"}
    stack = defaultdict(list)
    top = defaultdict(float)
    stage_wall = defaultdict(float)
    stage_cpu = defaultdict(float)
    for e in ev:
        if e["ph"] == "B":
            stack[e["tid"]].append(e)
        elif e["ph"] == "E":
            b = stack[e["tid"]].pop()
            assert b["name"] == e["name"], (b, e)
            dt = (e["ts"] - b["ts"]) / 1e6
            stage_wall[e["name"]] += dt
            stage_cpu[e["name"]] += e["args"]["cpu_ms"] / 1e3
            if not stack[e["tid"]]:
                top[e["tid"]] += dt
    assert all(not s for s in stack.values()), "unbalanced"
    wall = other["wall_s"]
    print(f"wall {wall:.2f} s, CPU {other['cpu_s']:.2f} s, busy {other['busy']:.2f} of {other['cores']} cores, "
          f"machine busy {other['machine_busy']:.2f}")
    for tid, t in sorted(top.items(), key=lambda x: names.get(x[0], "")):
        print(f"  {names.get(tid, tid):>10}: in a stage {t:6.2f} s = {t / wall:.2f} of the run")
    print("  stage            wall-s   CPU-s (own thread)")
    for k in sorted(stage_wall, key=lambda k: -stage_wall[k]):
        print(f"  {k:<16} {stage_wall[k]:6.2f}  {stage_cpu[k]:6.2f}")
    # how many threads had work at each instant (inside an outermost span, waits
    # for another task's lock not counted): the pipeline's own parallelism,
    # whatever share of the machine the other users left it
    edges = []
    depth = defaultdict(int)
    for e in ev:
        if e["ph"] not in "BE" or e["name"].startswith("wait"):
            continue
        t = e["ts"] / 1e6
        if e["ph"] == "B":
            if depth[e["tid"]] == 0:
                edges.append((t, 1))
            depth[e["tid"]] += 1
        else:
            depth[e["tid"]] -= 1
            if depth[e["tid"]] == 0:
                edges.append((t, -1))
    edges.sort()
    hist = defaultdict(float)
    level, prev = 0, 0.0
    for t, dlt in edges:
        hist[level] += t - prev
        level, prev = level + dlt, t
    hist[level] += wall - prev
    ncores = other["cores"]
    share = " ".join(f"{k}: {hist[k] / wall:.2f}" for k in sorted(hist))
    used = sum(min(k, ncores) * v for k, v in hist.items()) / (ncores * wall)
    print(f"  threads with work (fraction of the wall time): {share}; timeline busy {used:.2f} of {ncores} cores")
    # the last second(s) with fewer than all cores busy, from the counter
    c = [(e["ts"] / 1e6, e["args"]["cartpend"]) for e in ev if e["ph"] == "C"]
    if c:
        ncores = other["cores"]
        idle = 0.0
        prev = 0.0
        for t, v in c:
            idle += max(0.0, ncores - v) * (t - prev)
            prev = t
        print(f"  core-seconds not used by cartpend (counter): {idle:.2f} of {ncores * wall:.2f}")


if __name__ == "__main__":
    main(sys.argv[1])
