#!/usr/bin/env bash
# Peak resident memory of armlab-cli sweep against the number of draws (issue 12: flat, rows stream to disk).
# Short 0.02 s CTC runs so that 10^5 draws take minutes, not hours; the rows have the same width as 10 s ones.
#   bench/sweep/memory.sh [build/app/armlab-cli] [draw counts...]
set -euo pipefail
cli=${1:-build/app/armlab-cli}
shift || true
[[ $# -gt 0 ]] && counts=("$@") || counts=(1000 10000 100000)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for n in "${counts[@]}"; do
  cat > "$work/spec.json" <<JSON
{"name": "memory", "base": {"preset": "s4_6_2_noise", "set": {"controllers": [{"kind": "ctc"}], "simulation.duration": 0.02}},
 "design": {"kind": "monte_carlo", "samples": $n},
 "factors": [{"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": -20, "max": 20}}]}
JSON
  rm -rf "$work/out"
  /usr/bin/time -f "%M %e" -o "$work/time" "$cli" sweep "$work/spec.json" --out "$work/out" --quiet --threads 2
  read -r kib seconds < "$work/time"
  echo "draws $n: peak RSS $((kib / 1024)) MiB, ${seconds} s, rows.csv $(du -h "$work/out/rows.csv" | cut -f1)"
done
