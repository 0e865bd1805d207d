#!/usr/bin/env bash
# Scaling of the cost per particle-step with the number of particles
# (issue #6, docs/performance.md "Scaling"): the quick preset's 30-degree wedge
# with soft particles only (X = 0, dt = 0.15 Rayleigh times of A) in cells of
# growing radius at the paper's filling height, N ~ 2 200 to ~ 200 000, timed
# on 1 and 2 threads with `shearzone bench`.
#
# The split radius keeps R_s / R_o = 47.6 / 75 and the disk turns at
# omega = 0.52 rad/s * 75 mm / R_o, so the disk's rim speed (and with it the
# particles' displacement per step, which sets how often the pair list is
# rebuilt) is the same in every cell: only N changes. Beds settle to
# KE/(m g d) < 1e-4 (looser than a run's 1e-6; the timing does not need more).
#
#   bench/scaling.sh [WORK_DIR]      # default runs/scaling; beds are cached there
#   env: RADII="75 106 150 235 336 475 707" (mm), TARGET=3e7 particle-steps per timing,
#        THREADS="1 2", SHEARZONE=build/shearzone,
#        PIN=CPU (1-thread runs pinned to that CPU with taskset; default none).
#        On a VM whose vCPUs are not equally fast, an unpinned 1-thread run
#        lands on either, and the cost ratios between cells then measure the
#        vCPUs as much as N; pinned passes on each CPU keep them apart.
# Writes WORK_DIR/scaling.csv and, with python3-matplotlib, WORK_DIR/scaling.png.
set -euo pipefail
cd "$(dirname "$0")/.."
WORK=${1:-runs/scaling}
RADII=${RADII:-"75 106 150 235 336 475 707"}
TARGET=${TARGET:-3e7}
THREADS=${THREADS:-"1 2"}
PIN=${PIN:-}
SZ=${SHEARZONE:-build/shearzone}
[ -x "$SZ" ] || make build
mkdir -p "$WORK"
csv="$WORK/scaling.csv"
echo "outer_radius_mm,particles,threads,steps,particle_steps_per_second,seconds_per_particle_step,neighbours_per_particle,contacts_per_particle,steps_per_rebuild,engine_bytes_per_particle,load_average_start,pinned_cpu" > "$csv"
for R in $RADII; do
  read -r RS OMEGA < <(python3 -c "r=float('$R'); print(r*47.6/75, 0.52*75/r)")
  sets=(--set sample.X=0 --set "cell.outer_radius=\"$R mm\"" --set "cell.split_radius=\"$RS mm\""
        --set "cell.omega=\"$OMEGA rad/s\"" --set prepare.settle_energy=1e-4)
  state="$WORK/bed_R$R.h5"
  echo "scaling: R_o = $R mm: preparing the bed (cached in $state)" >&2
  n=$("$SZ" bench "${sets[@]}" --steps 0 --json --state "$state" | python3 -c "import json,sys; print(json.load(sys.stdin)['particles'])")
  steps=$(python3 -c "print(max(100, int(float('$TARGET')/$n)))")
  for T in $THREADS; do
    echo "scaling: R_o = $R mm, N = $n, $T thread(s), $steps steps" >&2
    pin=(); [ -n "$PIN" ] && [ "$T" = 1 ] && pin=(taskset -c "$PIN")
    "${pin[@]}" "$SZ" bench "${sets[@]}" --steps "$steps" --threads "$T" --json --state "$state" > "$WORK/R${R}_t$T.json"
    python3 - "$WORK/R${R}_t$T.json" "$R" "${pin[2]:-}" >> "$csv" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
ps = j["particle_steps_per_second"]
print(",".join(str(v) for v in [sys.argv[2], j["particles"], j["threads"], j["steps"], ps, 1.0 / ps,
      j["neighbours_per_particle"], j["contacts_per_particle"], j["steps_per_rebuild"],
      j["engine_bytes_per_particle"], j["load_average_start"], sys.argv[3]]))
PY
  done
done
cat "$csv"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 bench/plot_scaling.py "$csv" "$WORK/scaling.png"
fi
