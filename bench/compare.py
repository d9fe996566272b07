#!/usr/bin/env python3
"""compare.py: issue 12's figures for two builds of cartpend, new/old.

Called by bench/compare.sh (which builds both).  Every row is measured for
the old and the new program in the same run, alternating, and reported as
the median of the runs, the ratio new/old and the goal met or missed.  The
exact frequency response is also compared point by point: events (folds,
Neimark-Sacker) in sigma1 and amplitudes against the old curve.
Standard library only.
"""
import argparse
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time

ap = argparse.ArgumentParser()
ap.add_argument("--old", required=True)
ap.add_argument("--old-src", required=True)
ap.add_argument("--old-name", default="old")
ap.add_argument("--new", required=True)
ap.add_argument("--new-src", required=True)
ap.add_argument("--quick", action="store_true")
ap.add_argument("--keep")
ap.add_argument("--no-stages", dest="stages", action="store_false",
                help="leave out the paper job's CPU per stage (5 more runs of each program)")
args = ap.parse_args()

PROG = {"old": os.path.abspath(args.old), "new": os.path.abspath(args.new)}
SRC = {"old": os.path.abspath(args.old_src), "new": os.path.abspath(args.new_src)}
tmp = os.path.abspath(args.keep) if args.keep else tempfile.mkdtemp(prefix="cartpend-compare.")
os.makedirs(tmp, exist_ok=True)
SLOW = 1 if args.quick else 3
rows = []          # (label, new, old, unit, goal text, met: True/False/None)
notes = []


def run_rss(which, argv, cwd=None, cpu=False):
    """Run one program of `which` build: (wall s, peak RSS MiB, output), and
    with cpu=True also its CPU seconds (user + sys, all threads), from wait4."""
    path = os.path.join(PROG[which], argv[0])
    t0 = time.perf_counter()
    p = subprocess.Popen([path] + argv[1:], cwd=cwd or SRC[which], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    # read the pipes in threads so a chatty child cannot block
    bufs = {"o": b"", "e": b""}

    def rd(k, f):
        bufs[k] = f.read()
    th = [threading.Thread(target=rd, args=("o", p.stdout)), threading.Thread(target=rd, args=("e", p.stderr))]
    for t in th:
        t.start()
    _, status, ru = os.wait4(p.pid, 0)
    t1 = time.perf_counter()
    for t in th:
        t.join()
    p.returncode = os.waitstatus_to_exitcode(status)
    text = bufs["e"].decode(errors="replace") + bufs["o"].decode(errors="replace")
    if p.returncode not in (0, 1):
        sys.stderr.write(text[-2000:])
        raise SystemExit(f"compare: {which}: {' '.join(argv)} exited {p.returncode}")
    if cpu:
        return t1 - t0, ru.ru_maxrss / 1024.0, text, ru.ru_utime + ru.ru_stime
    return t1 - t0, ru.ru_maxrss / 1024.0, text


CPU = {}  # label -> {"old": median CPU s, "new": ...} of the last paired() call


def paired(argv_fn, n, rss=False):
    """Median wall time of n alternating runs of old and new; their median
    CPU seconds (user + sys) are left in CPU["last"] (wall is noisy on a
    shared machine, CPU much less)."""
    res = {"old": [], "new": []}
    cpu = {"old": [], "new": []}
    last = {}
    for i in range(n):
        for w in (("old", "new") if i % 2 == 0 else ("new", "old")):
            t, m, text, c = run_rss(w, argv_fn(w, i), cpu=True)
            res[w].append(t)
            cpu[w].append(c)
            last[w] = (m, text)
    CPU["last"] = {w: statistics.median(cpu[w]) for w in cpu}
    return {w: statistics.median(res[w]) for w in res}, last


def add_cpu(label, scale=1e3, unit="ms"):
    """A row with the CPU seconds of the last paired() call."""
    c = CPU["last"]
    add(label, c["new"] * scale, c["old"] * scale, unit, "", None)


def add(label, new, old, unit, goal, met, peer=None):
    """One table row.  old: the old program's figure (0: none); peer: a
    (name, value) the goal is stated against instead (scipy, matplotlib),
    then the ratio is new/peer."""
    rows.append((label, new, old, unit, goal, met, peer))
    # as it comes, for long runs; the table follows at the end
    ref = f"{peer[0]} {peer[1]:.4g}" if peer else f"old {old:.4g}"
    print(f"row: {label}: new {new:.4g} {ref} {unit} ({goal or '-'}: "
          f"{'-' if met is None else ('met' if met else 'MISSED')})", flush=True)


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def stage_totals(text):
    m = re.search(r"stage totals \(summed over workers\): (.*)", text)
    out = {}
    if m:
        for k, v in re.findall(r"([a-z]+) ([0-9.]+) s", m.group(1)):
            out["analyse" if k == "analysis" else k] = float(v)  # the stage's two spellings
    return out


# ---- inputs shared by both programs ---------------------------------------
# the release's own example file: both programs read it (later keys, e.g.
# analysis.hb, would be unknown to the old one)
hyst_src = os.path.join(SRC["old"], "cases/examples/hysteresis.yaml")
hyst = open(hyst_src).read()
hyst_nosweep = hyst.replace("sweeps: true", "sweeps: false")
assert hyst_nosweep != hyst, "hysteresis.yaml: 'sweeps: true' not found"
write(f"{tmp}/hyst_nosweep.yaml", hyst_nosweep)
write(f"{tmp}/hyst_sweep.yaml", hyst)
write(f"{tmp}/one.yaml", """name: one
model: full
parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, f: 0.005, p: 0.95}
initial: {xi: 0.02, theta: 0.3}
time: {tau_end: 200, dtau: 0.05}
solver: {method: adams, rtol: 1.0e-10, atol: 1.0e-12}
""")
write(f"{tmp}/frames1000.yaml", """name: frames1000
model: full
parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, f: 0.005, p: 0.95}
initial: {xi: 0.02, theta: 0.3}
time: {tau_end: 200, dtau: 0.05}
analysis: {exact: false}
animation: {width: 1280, height: 720, time_unit: tau, start: 0, end: 99.9, fps: 10}
""")
fig02 = os.path.join(SRC["old"], "cases/paper/fig02.yaml")  # as hyst_src
# the figure row times simulation + figures: the exact response left out
write(f"{tmp}/fig02_plot.yaml", open(fig02).read().rstrip("\n") + "\nanalysis: {exact: false, sweeps: false}\n")
write(f"{tmp}/fig02_th.yaml", open(fig02).read().rstrip("\n") + "\nanalysis: {enabled: false}\n")

# ---- start-up ---------------------------------------------------------------
med, _ = paired(lambda w, i: ["cartpend", "--version"], 11)
add("cartpend --version", med["new"] * 1e3, med["old"] * 1e3, "ms", "< 10 ms and >= 8x faster",
    med["new"] < 0.010 and med["new"] <= med["old"] / 8)
add_cpu("  the same, CPU (user + sys)")
med, _ = paired(lambda w, i: ["cartpend", "check", fig02], 11)
add("cartpend check fig02.yaml", med["new"] * 1e3, med["old"] * 1e3, "ms", "< 10 ms and >= 8x faster",
    med["new"] < 0.010 and med["new"] <= med["old"] / 8)
add_cpu("  the same, CPU (user + sys)")
med, _ = paired(lambda w, i: ["cartpend", "-q", "simulate", f"{tmp}/one.yaml", "-o", f"{tmp}/sim-{w}"], 7)
# the scipy process of issue 12 (solve_ivp, same case, whole process): 363 ms
add("simulate one case (tau 0..200, rtol 1e-10)", med["new"] * 1e3, med["old"] * 1e3, "ms", "", None)
add_cpu("  the same, CPU (user + sys)")
add("simulate one case: against the scipy process (363 ms)", med["new"] * 1e3, 0.0, "ms",
    "<= 0.1 x scipy (36.3 ms)", med["new"] <= 0.0363, peer=("scipy", 363.0))

# ---- exact frequency response ------------------------------------------------
exact = {"old": [], "new": []}
logs = {}
for i in range(SLOW):
    for w in (("old", "new") if i % 2 == 0 else ("new", "old")):
        t, m, text = run_rss(w, ["cartpend", "analyse", f"{tmp}/hyst_nosweep.yaml", "-o", f"{tmp}/exact-{w}"])
        st = stage_totals(text)
        exact[w].append(st.get("analyse", t))
        logs[w] = text
e_old, e_new = statistics.median(exact["old"]), statistics.median(exact["new"])
add("exact FRC hysteresis.yaml, sweeps off (analyse stage)", e_new, e_old, "s", ">= 10x faster",
    e_new <= e_old / 10)


def events(w):
    s = json.load(open(f"{tmp}/exact-{w}/hysteresis/summary.json"))
    if "methods" in s:  # the analysis registry's summary: events with full precision
        return [(e["kind"], float(e["sigma1"])) for e in s["methods"]["exact"]["events"]]
    txt = s["exact"]["intervals_text"]  # v0.1.0: the text, 8 digits
    return [(k, float(v)) for k, v in re.findall(r"(fold|Neimark-Sacker|branch point|period doubling) at sigma1 = ([-+0-9.eE]+)", txt)]


def branches(w):
    br = {}
    with open(f"{tmp}/exact-{w}/hysteresis/exact_frc.csv") as f:
        for r in csv.DictReader(x for x in f if not x.startswith("#")):
            br.setdefault(r["branch"], []).append((float(r["sigma1"]), float(r["amp_xi"]), float(r["amp_theta"])))
    return [br[k] for k in sorted(br)]


ev_old, ev_new = events("old"), events("new")
dev = 0.0
if [k for k, _ in ev_old] != [k for k, _ in ev_new]:
    dev = float("inf")
    notes.append(f"events differ: old {ev_old}, new {ev_new}")
else:
    dev = max([abs(a[1] - b[1]) for a, b in zip(ev_old, ev_new)] or [0.0])
add(f"  fold/NS sigma1, {len(ev_new)} events: max |new - old|", dev, 0.0, "", "<= 1e-7", dev <= 1e-7)


def lagrange(us, vs, u):
    s = 0.0
    for i, (ui, vi) in enumerate(zip(us, vs)):
        w = vi
        for j, uj in enumerate(us):
            if j != i:
                w *= (u - uj) / (ui - uj)
        s += w
    return s


def curve_dev(old, new):
    """Largest amplitude difference of the new points from the old (dense)
    curve: the old curve is interpolated (degree 4 in its chord length)
    around each new point; where the curve runs steeply in sigma1 (a fold),
    the distance normal to it in the (sigma1, amplitude) plane is used."""
    worst = [0.0, 0.0]
    chord = [0.0]
    for a, b in zip(old, old[1:]):
        chord.append(chord[-1] + ((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2) ** 0.5)
    for q in new:
        k = min(range(len(old)), key=lambda i: (old[i][0] - q[0]) ** 2 + (old[i][1] - q[1]) ** 2 + (old[i][2] - q[2]) ** 2)
        lo = max(0, min(k - 2, len(old) - 5))
        idx = list(range(lo, min(lo + 5, len(old))))
        us = [chord[i] for i in idx]
        for c in (1, 2):
            fs = [old[i][0] for i in idx]
            vs = [old[i][c] for i in idx]
            # closest point of the interpolant to q in (sigma1, amp): golden search
            a_, b_ = us[0], us[-1]
            g = (5 ** 0.5 - 1) / 2
            dist = lambda u: (lagrange(us, fs, u) - q[0]) ** 2 + (lagrange(us, vs, u) - q[c]) ** 2
            x1, x2 = b_ - g * (b_ - a_), a_ + g * (b_ - a_)
            for _ in range(80):
                if dist(x1) < dist(x2):
                    b_ = x2
                else:
                    a_ = x1
                x1, x2 = b_ - g * (b_ - a_), a_ + g * (b_ - a_)
            u = 0.5 * (a_ + b_)
            # same sigma1 where the curve is not steep: Newton on sigma1(u) = q
            h = 1e-7 * (us[-1] - us[0])
            for _ in range(20):
                d1 = (lagrange(us, fs, u + h) - lagrange(us, fs, u - h)) / (2 * h)
                dv = (lagrange(us, vs, u + h) - lagrange(us, vs, u - h)) / (2 * h)
                if abs(d1) < 0.2 * abs(dv):
                    break
                u -= (lagrange(us, fs, u) - q[0]) / d1
            worst[c - 1] = max(worst[c - 1], dist(u) ** 0.5)
    return worst


bo, bn = branches("old"), branches("new")
if len(bo) != len(bn):
    notes.append(f"exact FRC: {len(bo)} branch(es) old, {len(bn)} new")
    amp = [float("inf")] * 2
else:
    amp = [0.0, 0.0]
    for o, n in zip(bo, bn):
        w = curve_dev(o, n)
        amp = [max(amp[0], w[0]), max(amp[1], w[1])]
npts_old, npts_new = sum(len(b) for b in bo), sum(len(b) for b in bn)
add(f"  amplitudes xi, theta ({npts_new} new points on the old {npts_old}): max |new - old|",
    max(amp), 0.0, "", "<= 1e-8", max(amp) <= 1e-8)
notes.append(f"exact FRC amplitude deviations: xi {amp[0]:.2e}, theta {amp[1]:.2e}; events old {ev_old}")

# ---- time sweeps ---------------------------------------------------------------
sw = {"old": [], "new": []}
for i in range(max(1, SLOW - 2)):
    for w in (("old", "new") if i % 2 == 0 else ("new", "old")):
        t, m, text = run_rss(w, ["cartpend", "analyse", f"{tmp}/hyst_sweep.yaml", "-o", f"{tmp}/sweep-{w}"])
        sw[w].append(stage_totals(text).get("analyse", t))
s_old = statistics.median(sw["old"]) - e_old
s_new = statistics.median(sw["new"]) - e_new
add("time sweeps up+down, hysteresis.yaml (analyse with - without)", s_new, s_old, "s", ">= 5x faster",
    s_new <= s_old / 5)


def jumps(w, name):
    pts = []
    with open(f"{tmp}/sweep-{w}/hysteresis/{name}") as f:
        for r in csv.DictReader(x for x in f if not x.startswith("#")):
            pts.append((float(r["sigma1"]), float(r["amp_theta"]), int(r["converged"])))
    # a jump: between two settled points the theta amplitude changes by > 20 %,
    # or the sweep leaves / regains settled (periodic) motion
    out = []
    for a, b in zip(pts, pts[1:]):
        if a[2] != b[2] or (a[2] and abs(a[1] - b[1]) > 0.2 * max(a[1], b[1])):
            out.append(round(0.5 * (a[0] + b[0]), 6))
    nconv = sum(p[2] for p in pts)
    return out, nconv, len(pts)


same = True
for name in ("sweep_up.csv", "sweep_down.csv"):
    jo, co, no = jumps("old", name)
    jn, cn, nn = jumps("new", name)
    same = same and jo == jn
    notes.append(f"{name}: jumps old {jo} (settled {co}/{no}), new {jn} (settled {cn}/{nn})")
add("  sweep jump locations (sigma1 intervals) identical", 1.0 if same else 0.0, 1.0, "", "same", same)

# ---- paper job ------------------------------------------------------------------
cold = {"old": [], "new": []}
warm = {"old": [], "new": []}
warm_cpu = {}
cold_cpu = {}
stg = {}
rss_paper = {}
for i in range(SLOW if not args.quick else 1):
    for w in (("old", "new") if i % 2 == 0 else ("new", "old")):
        out = f"{tmp}/paper-{w}"
        shutil.rmtree(out, ignore_errors=True)
        t, m, text, c = run_rss(w, ["cartpend", "run", "-o", out], cpu=True)
        cold[w].append(t)
        cold_cpu.setdefault(w, []).append(c)
        rss_paper[w] = max(rss_paper.get(w, 0.0), m)
        stg.setdefault(w, []).append(stage_totals(text))
        t, m, text, c = run_rss(w, ["cartpend", "run", "-o", out], cpu=True)
        warm[w].append(t)
        warm_cpu.setdefault(w, []).append(c)
c_old, c_new = statistics.median(cold["old"]), statistics.median(cold["new"])
add("paper job cold (cartpend run, empty OUT)", c_new, c_old, "s", "< 10 s", c_new < 10.0)
add("  cold, CPU seconds (user + sys, all threads)", statistics.median(cold_cpu["new"]),
    statistics.median(cold_cpu["old"]), "s", "2 cores: >= half of it in wall", None)
for k in ("simulate", "analyse", "figures", "frames"):
    vo = statistics.median(s.get(k, 0.0) for s in stg["old"])
    vn = statistics.median(s.get(k, 0.0) for s in stg["new"])
    add(f"  cold, stage {k} (seconds summed over workers)", vn, vo, "s", "", None)
# CPU seconds per stage (all threads): each command runs the stages before
# it, so the differences of cumulative commands split the paper job
cum = {}
steps = [("simulate", ["simulate"]), ("analyse", ["analyse"]), ("figures", ["plot"]),
         ("frames", ["render"]), ("report", ["run"])]
for w in (("old", "new") if args.stages else ()):
    prev = 0.0
    for k, cmd in steps:
        out = f"{tmp}/cum-{w}-{k}"
        shutil.rmtree(out, ignore_errors=True)
        _, _, _, cpu = run_rss(w, ["cartpend", "-q"] + cmd + ["-o", out], cpu=True)
        cum[(w, k)] = cpu - prev
        prev = cpu
        shutil.rmtree(out, ignore_errors=True)
w_old, w_new = statistics.median(warm["old"]), statistics.median(warm["new"])
add("paper job warm (nothing changed)", w_new, w_old, "s", "< 0.3 s", w_new < 0.3)
add("  warm, CPU seconds (user + sys)", statistics.median(warm_cpu["new"]), statistics.median(warm_cpu["old"]), "s", "", None)
add("peak RSS, paper job cold", rss_paper["new"], rss_paper["old"], "MiB", "stated", None)
for k, _ in (steps if args.stages else ()):
    add(f"  cold, CPU seconds (user+sys, all threads): {k}", cum[("new", k)], cum[("old", k)], "s", "", None)

# ---- frames ------------------------------------------------------------------------
fps = {}
fcpu = {}  # end-to-end CPU ms per frame, all threads: the load-independent figure
for w in ("old", "new"):
    vals, cvals = [], []
    for i in range(SLOW):
        _, _, text = run_rss(w, ["bench_render", "-n", "300"], cwd=tmp)
        m = re.search(r"end to end\s+[0-9.]+ ms/frame\s+([0-9.]+) frames/s", text)
        if m:
            vals.append(float(m.group(1)))
        m = re.search(r"CPU time.*end to end ([0-9.]+) ms", text)
        if m:
            cvals.append(float(m.group(1)))
    fps[w] = statistics.median(vals) if vals else float("nan")
    fcpu[w] = statistics.median(cvals) if cvals else float("nan")
add("frames/s end to end 1280x720 (bench_render)", fps["new"], fps["old"], "1/s", ">= 150 frames/s",
    fps["new"] >= 150)
add("  end-to-end CPU per frame, all threads (2 cores: <= 13.3 ms for 150/s)", fcpu["new"], fcpu["old"], "ms",
    "<= 13.3 ms", fcpu["new"] <= 2000.0 / 150)
add("frames/s: against the 2D matplotlib peer (48.5 frames/s)", fps["new"], 0.0, "1/s", ">= 3 x peer",
    fps["new"] >= 3 * 48.5, peer=("matplotlib", 48.5))
rssf = {}
tf = {}
for w in ("old", "new"):
    out = f"{tmp}/frames-{w}"
    shutil.rmtree(out, ignore_errors=True)
    t, m, text = run_rss(w, ["cartpend", "render", f"{tmp}/frames1000.yaml", "-o", out])
    nfr = len([x for x in os.listdir(f"{out}/frames1000/frames")]) if os.path.isdir(f"{out}/frames1000/frames") else 0
    rssf[w], tf[w] = m, t
    notes.append(f"1000-frame render ({w}): {nfr} frames, {t:.2f} s, peak RSS {m:.0f} MiB")
add("peak RSS, 1000-frame render 1280x720", rssf["new"], rssf["old"], "MiB", "stated", None)

# ---- one figure type ------------------------------------------------------------------
# the release's job: simulation, the asymptotics (no exact response) and
# every figure fig02 gets; the new program computes more in it (modal
# averaging, its figures, CSVs at round-trip precision)
med, _ = paired(lambda w, i: ["cartpend", "-q", "plot", f"{tmp}/fig02_plot.yaml", "--formats", "png,pdf", "--dpi", "300", "-o",
                              f"{tmp}/plot-{w}-{i}"], 5)
add("plot fig02, asymptotics on (3 cases, PNG 300 dpi + PDF)", med["new"], med["old"], "s", "", None)
add_cpu("  the same, CPU (user + sys, all threads)", 1.0, "s")
# issue 12's job: 3 cases + the 2x2 time-history figure, PNG 300 dpi + PDF,
# against matplotlib drawing it (0.78 s); the release cannot switch the
# analysis off, so this row has no old figure
tim = {"wall": [], "cpu": []}
for i in range(7):
    out = f"{tmp}/plot-th-{i}"
    t, m, text, c = run_rss("new", ["cartpend", "-q", "plot", f"{tmp}/fig02_th.yaml", "--formats", "png,pdf", "--dpi", "300",
                                    "-o", out], cpu=True)
    tim["wall"].append(t)
    tim["cpu"].append(c)
    shutil.rmtree(out, ignore_errors=True)
th_wall, th_cpu = statistics.median(tim["wall"]), statistics.median(tim["cpu"])
add("one figure type: fig02 time history only (analysis off), wall", th_wall, 0.0, "s",
    "<= 0.078 s (10x matplotlib 0.78 s)", th_wall <= 0.078, peer=("matplotlib", 0.78))
add("  the same, CPU seconds (user + sys, all threads)", th_cpu, 0.0, "s", "", None)

# ---- table ----------------------------------------------------------------------------
print(f"\ncartpend benchmark: new = {SRC['new']} vs old = {args.old_name}; "
      f"medians of paired runs ({'quick' if args.quick else 'full'}); machine load {os.getloadavg()[0]:.1f}\n")
W = 64
print(f"| {'goal / figure':<{W}} | {'new':>10} | {'old/peer':>17} | {'ratio':>6} | met? | {'goal':<34} |")
print(f"|{'-' * (W + 2)}|{'-' * 12}|{'-' * 19}|{'-' * 8}|------|{'-' * 36}|")
for label, n, o, unit, goal, met, peer in rows:
    fmt = (lambda v: f"{v:.3g} {unit}".strip()) if unit else (lambda v: f"{v:.2e}")
    if peer:
        ref, ratio = f"{peer[0]} {fmt(peer[1])}", f"{n / peer[1]:.3f}"
    else:
        ref, ratio = (fmt(o), f"{n / o:.3f}") if o else ("", "")
    ms = "" if met is None else ("yes" if met else "NO")
    cell = label.replace("|", "\\|")  # a Markdown table: |x| inside a cell escaped
    print(f"| {cell:<{W}} | {fmt(n):>10} | {ref:>17} | {ratio:>6} | {ms:<4} | {goal:<34} |")
print()
for n in notes:
    print("note:", n)
if not args.keep:
    shutil.rmtree(tmp, ignore_errors=True)
else:
    print("outputs kept in", tmp)
