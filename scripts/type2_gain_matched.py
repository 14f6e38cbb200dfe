#!/usr/bin/env python3
"""Type-2 fuzzy PD IK against a gain-matched type-1 loop under noise (issue 15 item 3; docs/results.md).

Run from the repository root after building armlab-cli:  python3 scripts/type2_gain_matched.py [build/app/armlab-cli]
The interval type-2 sets with footprint 0.1 lower the slope of the inference at the origin to 0.740916 x type-1's
on both inputs (central difference, h = 1e-4), so the loop's small-signal gain kF ke s / (1 + kF kd s) is that of a
type-1 loop with kF = 30 x 0.740916 = 22.2275. For the 2-link, SCARA and PUMA 560 set-ups of the
*_fuzzy_t2_noise presets (seed 1, noise 0.01 on the target and the joints) it runs type-1 (kF 30), the gain-matched
type-1 and type-2 (0.1) through 'armlab-cli ik --scenario' and prints the RMS error and joint rate over t >= 8 s.
The set-points of the SCARA and the PUMA are read from the presets' CSV (written first, to the working folder).
"""
import csv, json, math, os, subprocess, sys, tempfile
cli = sys.argv[1] if len(sys.argv) > 1 else "build/app/armlab-cli"
folder = tempfile.mkdtemp()
for preset in ("scara_fuzzy_t2_noise", "puma560_fuzzy_t2_noise"):
    subprocess.run([cli, "ik", "--preset", preset, "--csv", os.path.join(folder, preset + ".csv")], check=True,
                   capture_output=True)
def row0(path):
    r = csv.reader(open(path)); h = next(r); v = next(r)
    return dict(zip(h, v))
cases = {
  "planar_2link": {"q0": [0.5, 0.5], "point": [-0.5, 0.8]},
}
s = row0(os.path.join(folder, "scara_fuzzy_t2_noise.csv"))
cases["scara"] = {"q0": [0, 1.5707963267948966, 1, 0], "point": [float(s[k]) for k in ("xd_x", "xd_y", "xd_z", "xd_yaw")]}
p = row0(os.path.join(folder, "puma560_fuzzy_t2_noise.csv"))
cases["puma560"] = {"q0": [0]*6, "point": [float(p[k]) for k in ("xd_x", "xd_y", "xd_z")]}
def rms_after(path, t0=8.0):
    r = csv.reader(open(path)); h = next(r)
    ei = [i for i, n in enumerate(h) if n.startswith("e_")]; qi = [i for i, n in enumerate(h) if n.startswith("qdot_")]
    se = sq = 0; n = 0
    for row in r:
        if float(row[1]) < t0: continue
        se += sum(float(row[i])**2 for i in ei); sq += sum(float(row[i])**2 for i in qi); n += 1
    return math.sqrt(se/n), math.sqrt(sq/n)
for model, c in cases.items():
    out = {}
    for label, method, fuzzy in [("type1 kF 30", "fuzzy_pd", {}), ("type1 kF 22.2275 (gain-matched)", "fuzzy_pd", {"kf": 22.2275}),
                                 ("type2 d0.1", "fuzzy_pd_t2", {"footprint": 0.1})]:
        sc = {"model": model, "method": method, "q0": c["q0"], "duration": 10, "step": 1e-3,
              "trajectory": {"kind": "point", "point": c["point"]}, "noise": {"target": 0.01, "joints": 0.01, "seed": 1}}
        if fuzzy: sc["fuzzy"] = fuzzy
        scenario_path, csv_path = os.path.join(folder, "gm.json"), os.path.join(folder, "gm.csv")
        json.dump(sc, open(scenario_path, "w"))
        res = json.loads(subprocess.run([cli, "ik", "--scenario", scenario_path, "--json", "--csv", csv_path], capture_output=True, text=True).stdout)
        f = res["figures"]
        iae = sum(v for k, v in f.items() if ".iae_" in k)
        e, q = rms_after(csv_path)
        out[label] = (e, q)
        print(f"{model:13s} {label:34s} RMS e {e:.4g}  RMS qdot {q:.4g}  sum IAE {iae:.4g}  converge {f[method+'.time_to_converge_s']}")
    b = out["type1 kF 22.2275 (gain-matched)"]; t = out["type2 d0.1"]
    print(f"   type2 / gain-matched type1: error {t[0]/b[0]:.4f}  rate {t[1]/b[1]:.4f}")
