#!/usr/bin/env python3
import json, math, os, re, sys
W = os.environ.get("W", "out/calibration")
seeds = [int(s) for s in sys.argv[1].split(",")]
fields = ["engrais1", "engrais2", "engrais3", "engrais4"]
deg = 180 / math.pi
def truth(s):
    t = open(f"{W}/s{s}/truth.txt").read()
    g = re.findall(r"\(([^)]*)\)", t)
    return [float(x) for x in g[0].split(",")] + [float(x) for x in g[1].split(",")]
def mounts(path):
    t = open(path).read()
    f = re.search(r"front: \{x: ([-\d.]+), y: ([-\d.]+), yaw: ([-\d.]+)\}", t)
    b = re.search(r"back: \{x: ([-\d.]+), y: ([-\d.]+), yaw: ([-\d.]+)\}", t)
    return [float(v) for v in f.groups()] + [float(v) for v in b.groups()]
print("| seed | true front yaw, y | true back yaw, y | yaw error front, back (deg) | offset difference error (mm) | lateral error front, back, mean anchor (mm) | same, measured anchor (mm) |")
print("|---|---|---|---|---|---|---|")
worst = [0,0,0,0]
for s in seeds:
    tr = truth(s)
    try:
        e = mounts(f"{W}/s{s}/cal.yaml")
    except Exception:
        print(f"| {s} | calibration failed: {open(f'{W}/s{s}/cal.err').read().strip()} |"); continue
    em = mounts(f"{W}/s{s}/calm.yaml") if os.path.exists(f"{W}/s{s}/calm.yaml") else None
    yf = (e[2] - tr[2]) * deg; yb = (math.remainder(e[5] - tr[5], 2*math.pi)) * deg
    dd = ((e[1] - e[4]) - (tr[1] - tr[4])) * 1000
    lf = (e[1] - tr[1]) * 1000; lb = (e[4] - tr[4]) * 1000
    m = f"{(em[1]-tr[1])*1000:+.1f}, {(em[4]-tr[4])*1000:+.1f}" if em else "-"
    worst[0] = max(worst[0], abs(yf), abs(yb)); worst[1] = max(worst[1], abs(dd))
    if em: worst[2] = max(worst[2], abs((em[1]-tr[1])*1000), abs((em[4]-tr[4])*1000))
    print(f"| {s} | {tr[2]*deg:+.2f} deg, {tr[1]*1000:+.1f} mm | {math.remainder(tr[5]-math.pi, 2*math.pi)*deg:+.2f} deg, {tr[4]*1000:+.1f} mm | {yf:+.3f}, {yb:+.3f} | {dd:+.1f} | {lf:+.1f}, {lb:+.1f} | {m} |")
print(f"\nworst |yaw error| {worst[0]:.3f} deg, worst |offset difference error| {worst[1]:.1f} mm, worst |lateral error| with the measured anchor {worst[2]:.1f} mm\n")
print("| seed | field | unperturbed | perturbed | calibrated (mean anchor) | calibrated (measured anchor) | true mounts given |")
print("|---|---|---|---|---|---|---|")
for s in seeds:
    for f in fields:
        row = []
        for c in ["base", "pert", "cal", "calm", "true"]:
            p = f"{W}/s{s}/{c}_{f}/summary.json"
            if not os.path.exists(p): row.append("-"); continue
            j = json.load(open(p))
            sc = j.get("score", j)
            ok = sc.get("success"); mse = sc.get("mse"); cr = len(sc.get("crushed", []))
            row.append(f"{'ok' if ok else 'FAIL'} {mse:.3g}" + (f" ({cr} crushed)" if cr else ""))
        base = None
        print(f"| {s} | {f} | " + " | ".join(row) + " |")

print("\n| field | condition | runs ok | mean MSE (m^2) | vs unperturbed |")
print("|---|---|---|---|---|")
for f in fields:
    base_mean = None
    for c, name in [("base", "unperturbed"), ("pert", "perturbed, graph's mounts"), ("cal", "calibrated, mean anchor"), ("calm", "calibrated, measured anchor"), ("true", "true mounts given")]:
        ms = []; ok = 0; n = 0
        for s in seeds:
            p = f"{W}/s{s}/{c}_{f}/summary.json"
            if not os.path.exists(p): continue
            j = json.load(open(p)); n += 1; ok += bool(j["success"]); ms.append(j["mse"])
        if not ms: continue
        m = sum(ms) / len(ms)
        if c == "base": base_mean = m
        rel = f"{(m / base_mean - 1) * 100:+.0f} %" if base_mean else ""
        print(f"| {f} | {name} | {ok}/{n} | {m:.3g} | {rel} |")
