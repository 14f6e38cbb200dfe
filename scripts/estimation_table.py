#!/usr/bin/env python3
"""The §4.6.2 noise case with and without each state estimator (docs/estimation.md, docs/results.md).

Run from the repository root after building armlab-cli:  python3 scripts/estimation_table.py [build/app/armlab-cli]
It runs `armlab-cli run --preset NAME --json` for s4_6_2_noise and its five estimator presets and prints, per
controller, IAE and chattering (both joints), max |e| after the settling time, and the verdict by the rule of
docs/estimation.md, fixed before the table was made:
  - chattering reduced:  mean chattering over the joints <= 0.5 x the run without an estimator;
  - tracking kept: total IAE <= 1.25 x without; worse: up to 2 x; lost: above 2 x.
With --consistency it also writes each Kalman preset's CSV (to a temporary folder) and prints, per joint, the
empirical variance of the position estimation error over t >= 2 s against the mean of the filter's P_q there.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

PRESETS = [("s4_6_2_noise", "none"), ("s4_6_2_noise_kalman", "kalman CV"), ("s4_6_2_noise_kalman_ca", "kalman CA"),
           ("s4_6_2_noise_ekf", "ekf"), ("s4_6_2_noise_high_gain", "high_gain"),
           ("s4_6_2_noise_sliding_mode", "sliding_mode")]


def run(cli, preset, extra=()):
    out = subprocess.run([cli, "run", "--preset", preset, "--json", *extra], check=True, capture_output=True,
                         text=True).stdout
    return {r["label"]: r for r in json.loads(out)["runs"]}


def verdict(base, run):
    mean = lambda r, key: sum(j[key] for j in r["joints"]) / len(r["joints"])
    total = lambda r, key: sum(j[key] for j in r["joints"])
    chatter = "reduced" if mean(run, "chattering") <= 0.5 * mean(base, "chattering") else "not reduced"
    ratio = total(run, "iae") / total(base, "iae")
    tracking = "kept" if ratio <= 1.25 else ("worse" if ratio <= 2.0 else "lost")
    return f"chattering {chatter}, tracking {tracking} (IAE ×{ratio:.2f})"


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    cli = args[0] if args else "build/app/armlab-cli"
    results = {preset: run(cli, preset) for preset, _ in PRESETS}
    base = results["s4_6_2_noise"]
    print("| controller | estimator | IAE j1 / j2 [rad·s] | max\\|e\\| t≥2 s j1 / j2 [rad] | chattering j1 / j2 [N·m] "
          "| verdict |")
    print("|---|---|---|---|---|---|")
    for label in base:
        for preset, name in PRESETS:
            r = results[preset][label]
            j = r["joints"]
            cells = [f"{j[0][k]:.3g} / {j[1][k]:.3g}" for k in ("iae", "max_error_after_settling", "chattering")]
            v = "—" if preset == "s4_6_2_noise" else verdict(base[label], r)
            print(f"| {label if name == 'none' else ''} | {name} | " + " | ".join(cells) + f" | {v} |")
    if "--consistency" in sys.argv:
        with tempfile.TemporaryDirectory() as folder:
            for preset in ("s4_6_2_noise_kalman", "s4_6_2_noise_kalman_ca", "s4_6_2_noise_ekf"):
                path = os.path.join(folder, "run.csv")
                subprocess.run([cli, "run", "--preset", preset, "--csv", path], check=True, capture_output=True)
                for label in base:
                    rows = list(csv.reader(open(f"{folder}/run-{label.lower()}.csv")))
                    head, data = rows[0], [[float(x) for x in row] for row in rows[1:]]
                    ratios = []
                    for joint in (1, 2):
                        e = head.index(f"q{joint}_est_error [rad]")
                        p = head.index(f"P_q{joint} [rad²]")
                        late = [row for row in data if row[0] >= 2.0]
                        mean_e = sum(row[e] for row in late) / len(late)
                        empirical = sum((row[e] - mean_e) ** 2 for row in late) / len(late)
                        predicted = sum(row[p] for row in late) / len(late)
                        ratios.append(f"{empirical / predicted:.2f} (bias {mean_e:.1e} rad)")
                    print(f"{preset} {label}: empirical var(q − q̂) / mean P_q, t ≥ 2 s: j1 {ratios[0]}, j2 {ratios[1]}")


if __name__ == "__main__":
    main()
