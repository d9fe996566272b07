#!/usr/bin/env python3
"""trace_check.py TRACE.json NCORES CASE:STAGE,STAGE... : a CARTPEND_TRACE file is
valid Chrome trace-event JSON whose B/E events balance and nest on every thread,
every thread with spans has a name, the CPU counter stays within the machine's
cores, and every CASE shows each of its STAGEs exactly once (group stages
under the group's name).  Prints what is wrong; exit status 1 then."""
import json
import os
import sys

def main():
    path, ncores, wants = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    d = json.load(open(path))  # valid JSON, or the traceback says where
    errs = []
    ev = d["traceEvents"]
    names = {e["tid"] for e in ev if e.get("ph") == "M" and e.get("name") == "thread_name"}
    stacks, seen, tids = {}, {}, set()
    last_ts = {}
    for e in ev:
        ph = e["ph"]
        if ph not in "BE":
            continue
        tid = e["tid"]
        tids.add(tid)
        if e["ts"] < last_ts.get(tid, 0):
            errs.append(f"thread {tid}: time goes back at {e}")
        last_ts[tid] = e["ts"]
        st = stacks.setdefault(tid, [])
        if ph == "B":
            st.append(e)
            key = (e["args"]["case"], e["name"])
            seen[key] = seen.get(key, 0) + 1
        else:
            if not st:
                errs.append(f"thread {tid}: E without B: {e}")
                continue
            b = st.pop()
            if b["name"] != e["name"]:
                errs.append(f"thread {tid}: '{b['name']}' closed by '{e['name']}'")
            if e["args"]["cpu_ms"] < 0:
                errs.append(f"negative CPU time in {e}")
    for tid, st in stacks.items():
        if st:
            errs.append(f"thread {tid}: {len(st)} span(s) never closed: {[b['name'] for b in st]}")
    for tid in tids - names:
        errs.append(f"thread {tid} has spans but no name")
    cores = os.cpu_count() or ncores
    cnt = [e for e in ev if e["ph"] == "C"]
    for e in cnt:
        v = e["args"]["cartpend"]
        if not (0 <= v <= cores + 0.5):
            errs.append(f"counter {v} outside 0..{cores} cores")
    o = d["otherData"]
    if o["cores"] != ncores or not (0 < o["busy"] <= cores / ncores + 0.1) or o["events_lost"]:
        errs.append(f"otherData: {o}")
    for w in wants:
        case, stages = w.split(":")
        for s in stages.split(","):
            n = seen.get((case, s), 0)
            if n != 1:
                errs.append(f"{case}: stage '{s}' {n} time(s) in the trace")
    for m in errs:
        print("trace_check:", m)
    return 1 if errs else 0

if __name__ == "__main__":
    sys.exit(main())
