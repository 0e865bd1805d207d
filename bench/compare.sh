#!/usr/bin/env bash
# shearzone vs LAMMPS vs LIGGGHTS on the benchmark anchors of issue #6
# (bench/anchor-hard.toml, bench/anchor-soft.toml): the same settled bed, the
# same number of shear steps, particle-steps per second on 1 and 2 cores.
#
#   bench/compare.sh [--steps N] [--repeat N] [--workloads "hard soft"] [--work DIR] [--skip-peers]
#
# The same settings as environment variables: STEPS (default 20000), REPEAT
# (2; the best run is kept), WORKLOADS ("hard soft"), WORK (runs/compare),
# SKIP_PEERS=1 (and ANCHORS, the folder of the anchor-W.toml configs, default
# bench: for testing this script on a smaller config). Per workload W it
#   1. prepares the bed once (settles it, untimed, and caches it in $WORK/W.h5;
#      later calls load it) and writes it for the peers:
#        build/shearzone bench bench/anchor-W.toml --steps 0 --state $WORK/W.h5 --write-lammps $WORK/W.data
#   2. times shearzone on 1 and 2 threads (JSON on stdout, progress on stderr):
#        build/shearzone bench bench/anchor-W.toml --steps $STEPS --threads T --json --state $WORK/W.h5
#      and, when it was built with MPI, on 2 ranks x 1 thread (docs/mpi.md):
#        mpirun -np 2 build/shearzone bench ... --threads 1 --json --state $WORK/W.h5
#   3. times LAMMPS (bench/lammps/anchor.in) and LIGGGHTS (bench/liggghts/anchor.in,
#      inputs made by bench/liggghts/prepare.py) on 1 process and mpirun -np 2;
#      particle-steps/s = atoms * steps / "Loop time"
# and prints a markdown table (also $WORK/compare.md) with the ratios, the
# machine, the versions and the load average, then issue #6's targets checked
# on this run (bench/compare_targets.py: measured, needed, met, and for each
# one not met what limits it, from the run's own measurements); raw numbers in
# $WORK/compare.json, the verdicts in $WORK/targets.json, every run's output
# in $WORK/logs/. Any failed run stops it with exit status 1.
#
# LAMMPS and LIGGGHTS are installed with apt-get when missing (Debian's
# `lammps` and `liggghts`); they are benchmark peers only, never shearzone
# dependencies. On a machine that other jobs load, the numbers (above all the
# 2-core ones) are not representative: the table shows the load average.
set -euo pipefail

STEPS=${STEPS:-20000}
REPEAT=${REPEAT:-2}
WORKLOADS=${WORKLOADS:-"hard soft"}
WORK=${WORK:-runs/compare}
SKIP_PEERS=${SKIP_PEERS:-0}

die() { echo "compare.sh: $*" >&2; exit 1; }
usage() { sed -n '2,/^set -euo pipefail/p' "$0" | sed '$d; s/^# \{0,1\}//'; }

while [ $# -gt 0 ]; do
  case "$1" in
    --steps) [ $# -ge 2 ] || die "--steps needs a value"; STEPS=$2; shift 2 ;;
    --repeat) [ $# -ge 2 ] || die "--repeat needs a value"; REPEAT=$2; shift 2 ;;
    --workloads) [ $# -ge 2 ] || die "--workloads needs a value"; WORKLOADS=$2; shift 2 ;;
    --work) [ $# -ge 2 ] || die "--work needs a value"; WORK=$2; shift 2 ;;
    --skip-peers) SKIP_PEERS=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
done
[[ "$STEPS" =~ ^[1-9][0-9]*$ ]] || die "STEPS must be a positive integer (got '$STEPS')"
[[ "$REPEAT" =~ ^[1-9][0-9]*$ ]] || die "REPEAT must be a positive integer (got '$REPEAT')"

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
ANCHORS=${ANCHORS:-bench}
for w in $WORKLOADS; do
  [ -f "$ANCHORS/anchor-$w.toml" ] || die "no config $ANCHORS/anchor-$w.toml for workload '$w' (known: hard soft)"
done
mkdir -p "$WORK/logs"
WORK=$(cd "$WORK" && pwd)
RESULTS="$WORK/results.tsv"
: > "$RESULTS"
command -v python3 > /dev/null || die "python3 is needed (apt-get install -y python3)"

# ---- tools ---------------------------------------------------------------
if [ "$SKIP_PEERS" != 1 ]; then
  need=()
  command -v lmp > /dev/null || need+=(lammps)
  command -v liggghts > /dev/null || need+=(liggghts)
  command -v mpirun > /dev/null || need+=(openmpi-bin)
  if [ ${#need[@]} -gt 0 ]; then
    echo "compare.sh: installing ${need[*]} (benchmark peers only)" >&2
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -qq || die "apt-get update failed"
    $SUDO apt-get install -y -qq "${need[@]}" || die "apt-get install ${need[*]} failed"
  fi
  for t in lmp liggghts mpirun; do command -v $t > /dev/null || die "$t not found after installing"; done
fi
MPIRUN=(mpirun -np 2)
[ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
[ "$(nproc)" -lt 2 ] && MPIRUN+=(--oversubscribe)

SZ=./build/shearzone
if [ ! -x "$SZ" ]; then
  echo "compare.sh: building shearzone (make build)" >&2
  make build > "$WORK/logs/build.log" 2>&1 || die "make build failed; see $WORK/logs/build.log"
fi
"$SZ" bench --help > /dev/null 2>&1 || die "$SZ has no 'bench' command (rebuild: make build)"
# shearzone on 2 MPI ranks too, when the build has MPI and mpirun is here.
SZ_MPI=0
if command -v mpirun > /dev/null && command -v ldd > /dev/null && ldd "$SZ" | grep -q libmpi; then SZ_MPI=1; fi

LOAD0=$(cut -d' ' -f1-3 /proc/loadavg)

# ---- helpers -------------------------------------------------------------
# run LABEL LOG CMD...: runs CMD with stdout+stderr in LOG, dies on failure
run() {
  local label=$1 log=$2; shift 2
  echo "compare.sh: $label" >&2
  local rc=0
  "$@" > "$log" 2>&1 || rc=$?
  [ $rc -eq 0 ] || { tail -n 20 "$log" >&2; die "$label failed (exit $rc); log: $log"; }
}

# particle-steps/s from shearzone's JSON (stdout only; anything before the
# first '{' is ignored); also checks steps, threads and ranks (default 1)
sz_rate() {
  python3 - "$1" "$2" "$3" "${4:-1}" <<'EOF'
import json, sys
path, steps, threads, ranks = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
text = open(path).read()
i = text.find("{")
if i < 0:
    sys.exit("no JSON object in %s" % path)
d, _ = json.JSONDecoder().raw_decode(text[i:])
for k in ("particles", "dt", "steps", "particle_steps_per_second", "threads"):
    if k not in d:
        sys.exit("%s: JSON lacks '%s'" % (path, k))
if int(d["steps"]) != steps or int(d["threads"]) != threads:
    sys.exit("%s: ran %s steps on %s threads, asked %d on %d" % (path, d["steps"], d["threads"], steps, threads))
if int(d.get("ranks", 1)) != ranks:
    sys.exit("%s: ran on %s ranks, asked %d" % (path, d.get("ranks", 1), ranks))
print("%.6g %d %.6g" % (d["particle_steps_per_second"], d["particles"], d["dt"]))
EOF
}

# particle-steps/s from a LAMMPS/LIGGGHTS log: atoms * steps / "Loop time"
peer_rate() {
  python3 - "$1" "$2" "$3" <<'EOF'
import re, sys
path, steps, procs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", open(path).read())
if not m:
    sys.exit("no 'Loop time' line in %s" % path)
t, p, s, n = float(m[-1][0]), int(m[-1][1]), int(m[-1][2]), int(m[-1][3])
if s != steps or p != procs:
    sys.exit("%s: %d steps on %d procs, asked %d on %d" % (path, s, p, steps, procs))
print("%.6g %d %.6g" % (n * s / t, n, t))
EOF
}

# record WORKLOAD CODE UNITS REPEAT RATE ATOMS EXTRA LOG
record() { printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$@" >> "$RESULTS"; }

# ---- runs ----------------------------------------------------------------
for w in $WORKLOADS; do
  cfg="$ANCHORS/anchor-$w.toml"
  L="$WORK/logs"
  run "$w: preparing the bed (cached in $WORK/$w.h5) and writing $WORK/$w.data" "$L/prepare-$w.log" \
    "$SZ" bench "$cfg" --steps 0 --state "$WORK/$w.h5" --write-lammps "$WORK/$w.data"
  if [ ! -s "$WORK/$w.data" ] || [ ! -s "$WORK/$w.data.params" ]; then die "$w: $WORK/$w.data(.params) not written"; fi

  for rep in $(seq 1 "$REPEAT"); do
    for t in 1 2; do
      out="$L/shearzone-$w-t$t-r$rep.json"
      echo "compare.sh: $w: shearzone, $t thread(s), $STEPS steps, repeat $rep" >&2
      rc=0
      OMP_NUM_THREADS=$t "$SZ" bench "$cfg" --steps "$STEPS" --threads "$t" --json --state "$WORK/$w.h5" \
        > "$out" 2> "$L/shearzone-$w-t$t-r$rep.stderr" || rc=$?
      [ $rc -eq 0 ] || { tail -n 20 "$L/shearzone-$w-t$t-r$rep.stderr" >&2; die "$w: shearzone ($t threads, repeat $rep) failed (exit $rc); see $out and ${out%.json}.stderr"; }
      r=$(sz_rate "$out" "$STEPS" "$t") || die "$w: cannot read shearzone's JSON in $out"
      read -r rate n dt <<< "$r"
      SZN=$n
      record "$w" shearzone "$t" "$rep" "$rate" "$n" "dt=$dt" "$out"
    done
    if [ "$SZ_MPI" = 1 ]; then
      out="$L/shearzone-$w-np2-r$rep.json"
      echo "compare.sh: $w: shearzone, 2 MPI ranks x 1 thread, $STEPS steps, repeat $rep" >&2
      rc=0
      OMP_NUM_THREADS=1 OMPI_MCA_mpi_yield_when_idle=1 "${MPIRUN[@]}" --bind-to none "$SZ" bench "$cfg" --steps "$STEPS" \
        --threads 1 --json --state "$WORK/$w.h5" > "$out" 2> "${out%.json}.stderr" || rc=$?
      [ $rc -eq 0 ] || { tail -n 20 "${out%.json}.stderr" >&2; die "$w: shearzone on 2 ranks (repeat $rep) failed (exit $rc); see $out"; }
      r=$(sz_rate "$out" "$STEPS" 1 2) || die "$w: cannot read shearzone's JSON in $out"
      record "$w" szranks 2 "$rep" "${r%% *}" "$SZN" "mpirun -np 2" "$out"
    fi
    # The machine's own 2-core ceiling: two independent 1-thread runs at
    # once (no shared data, no synchronisation); their summed rate is what
    # perfect 2-thread scaling could reach here (on a VM whose two vCPUs
    # share a physical core or memory path, well below 2x).
    echo "compare.sh: $w: two 1-thread shearzone runs at once, repeat $rep" >&2
    pa="$L/shearzone-$w-pair-a-r$rep.json"; pb="$L/shearzone-$w-pair-b-r$rep.json"
    OMP_NUM_THREADS=1 "$SZ" bench "$cfg" --steps "$STEPS" --threads 1 --json --state "$WORK/$w.h5" \
      > "$pa" 2> "${pa%.json}.stderr" &
    pid=$!
    rc=0
    OMP_NUM_THREADS=1 "$SZ" bench "$cfg" --steps "$STEPS" --threads 1 --json --state "$WORK/$w.h5" \
      > "$pb" 2> "${pb%.json}.stderr" || rc=$?
    wait "$pid" || rc=$?
    [ $rc -eq 0 ] || die "$w: the paired 1-thread runs failed (exit $rc); see $pa, $pb"
    ra=$(sz_rate "$pa" "$STEPS" 1) || die "$w: cannot read $pa"
    rb=$(sz_rate "$pb" "$STEPS" 1) || die "$w: cannot read $pb"
    sum=$(python3 -c "import sys; print('%.6g' % (float(sys.argv[1]) + float(sys.argv[2])))" "${ra%% *}" "${rb%% *}")
    record "$w" szpair 2 "$rep" "$sum" "$SZN" "a=${ra%% *},b=${rb%% *}" "$pa"
    # Each vCPU alone (1 thread pinned with taskset): on a VM the two need
    # not be equally fast (a busy neighbour on a shared physical core or
    # cache), and then even perfect 2-thread scaling reaches only
    # (vCPU 0 + vCPU 1) / the faster one.
    if command -v taskset > /dev/null && [ "$(nproc)" -ge 2 ]; then
      for c in 0 1; do
        out="$L/shearzone-$w-cpu$c-r$rep.json"
        echo "compare.sh: $w: shearzone, 1 thread pinned to CPU $c, repeat $rep" >&2
        rc=0
        OMP_NUM_THREADS=1 taskset -c "$c" "$SZ" bench "$cfg" --steps "$STEPS" --threads 1 --json --state "$WORK/$w.h5" \
          > "$out" 2> "${out%.json}.stderr" || rc=$?
        [ $rc -eq 0 ] || die "$w: the 1-thread run pinned to CPU $c failed (exit $rc); see $out"
        r=$(sz_rate "$out" "$STEPS" 1) || die "$w: cannot read $out"
        record "$w" szcpu "$c" "$rep" "${r%% *}" "$SZN" "taskset -c $c" "$out"
      done
    fi
  done

  [ "$SKIP_PEERS" = 1 ] && continue
  run "$w: LIGGGHTS inputs ($WORK/$w-liggghts)" "$L/liggghts-prepare-$w.log" \
    python3 bench/liggghts/prepare.py "$WORK/$w.data" "$WORK/$w-liggghts"
  for rep in $(seq 1 "$REPEAT"); do
    for np in 1 2; do
      pre=(); [ "$np" = 2 ] && pre=("${MPIRUN[@]}")
      log="$L/lammps-$w-np$np-r$rep.log"
      run "$w: LAMMPS, $np proc(s), $STEPS steps, repeat $rep" "${log%.log}.out" \
        env OMP_NUM_THREADS=1 "${pre[@]}" lmp -nocite -log "$log" -var data "$WORK/$w.data" -var nsteps "$STEPS" \
        -in bench/lammps/anchor.in
      r=$(peer_rate "$log" "$STEPS" "$np") || die "$w: cannot read LAMMPS' loop time in $log"
      read -r rate n secs <<< "$r"
      [ "$n" = "$SZN" ] || die "$w: LAMMPS ran $n atoms, shearzone $SZN particles ($log)"
      record "$w" lammps "$np" "$rep" "$rate" "$n" "loop=$secs" "$log"

      log="$L/liggghts-$w-np$np-r$rep.log"
      run "$w: LIGGGHTS, $np proc(s), $STEPS steps, repeat $rep" "${log%.log}.out" \
        env OMP_NUM_THREADS=1 "${pre[@]}" liggghts -log "$log" -var dir "$WORK/$w-liggghts" -var nsteps "$STEPS" \
        -in bench/liggghts/anchor.in
      r=$(peer_rate "$log" "$STEPS" "$np") || die "$w: cannot read LIGGGHTS' loop time in $log"
      read -r rate n secs <<< "$r"
      [ "$n" = "$SZN" ] || die "$w: LIGGGHTS ran $n atoms, shearzone $SZN particles ($log)"
      record "$w" liggghts "$np" "$rep" "$rate" "$n" "loop=$secs" "$log"
    done
  done
done
LOAD1=$(cut -d' ' -f1-3 /proc/loadavg)

# ---- versions, machine, table --------------------------------------------
SZV="$("$SZ" --version 2>/dev/null | head -n1 || true) ($(git rev-parse --short HEAD 2>/dev/null || echo '?')$(git diff --quiet 2>/dev/null || echo '+dirty'))"
SZK=$(python3 -c 'import json,sys
t=open(sys.argv[1]).read(); print(json.JSONDecoder().raw_decode(t[t.find("{"):])[0].get("kernel","?"))' \
  "$(ls "$WORK"/logs/shearzone-*-t1-r1.json | head -n1)" 2>/dev/null || echo '?')
SZV="$SZV, pair kernel $SZK"
LMPV="-"; LIGV="-"; MPIV="-"
if [ "$SKIP_PEERS" != 1 ]; then
  LMPV=$(grep -h -m1 -o 'LAMMPS ([^)]*)' "$WORK"/logs/lammps-*-np1-r1.log | head -n1 || true)
  LIGV=$(grep -h -m1 -o 'LIGGGHTS-PUBLIC [0-9.]*' "$WORK"/logs/liggghts-*-np1-r1.out "$WORK"/logs/liggghts-*-np1-r1.log 2>/dev/null | head -n1 || true)
  MPIV=$(mpirun --version 2>/dev/null | head -n1 || true)
fi
CPU=$(lscpu 2>/dev/null | sed -n 's/^Model name:[[:space:]]*//p' | head -n1)
export STEPS REPEAT WORKLOADS SKIP_PEERS LOAD0 LOAD1 SZV LMPV LIGV MPIV CPU
NPROC=$(nproc)
export NPROC
python3 - "$RESULTS" "$WORK/compare.md" "$WORK/compare.json" <<'EOF'
import json, os, sys
results, md_path, json_path = sys.argv[1:4]
E = os.environ
rows = [l.rstrip("\n").split("\t") for l in open(results) if l.strip()]
runs = {}
for w, code, units, rep, rate, n, extra, log in rows:
    runs.setdefault(w, {}).setdefault("%s%s" % (code, units), []).append(
        {"repeat": int(rep), "particle_steps_per_second": float(rate), "particles": int(n), "info": extra, "log": log})
cols = ["shearzone1", "shearzone2", "szranks2", "szpair2", "szcpu0", "szcpu1", "lammps1", "lammps2", "liggghts1", "liggghts2"]
best = {w: {c: max((r["particle_steps_per_second"] for r in runs[w].get(c, [])), default=None) for c in cols}
        for w in runs}

def fmt(x):
    return "–" if x is None else "%.2f M" % (x / 1e6)

def ratio(a, b):
    return "–" if a is None or b is None else "%.2f" % (a / b)

workloads = [w for w in E["WORKLOADS"].split() if w in runs]
out = []
out.append("### shearzone vs LAMMPS vs LIGGGHTS: particle-steps per second (best of %s, %s shear steps)" % (E["REPEAT"], E["STEPS"]))
out.append("")
out.append("| workload | particles | shearzone 1 thr | shearzone 2 thr | LAMMPS 1 | LAMMPS 2 | LIGGGHTS 1 | LIGGGHTS 2 "
           "| sz1/LAMMPS1 | sz2/LAMMPS2 | sz1/LIGGGHTS1 | sz2/LIGGGHTS2 | sz2/sz1 | ceiling/sz1 |")
out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for w in workloads:
    b = best[w]
    n = runs[w]["shearzone1"][0]["particles"]
    out.append("| %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
        w, n, fmt(b["shearzone1"]), fmt(b["shearzone2"]), fmt(b["lammps1"]), fmt(b["lammps2"]),
        fmt(b["liggghts1"]), fmt(b["liggghts2"]), ratio(b["shearzone1"], b["lammps1"]),
        ratio(b["shearzone2"], b["lammps2"]), ratio(b["shearzone1"], b["liggghts1"]),
        ratio(b["shearzone2"], b["liggghts2"]), ratio(b["shearzone2"], b["shearzone1"]),
        ratio(b["szpair2"], b["shearzone1"])))
if any(best[w]["szranks2"] for w in workloads):
    out.append("")
    out.append("| workload | shearzone 1 rank x 2 thr | shearzone 2 ranks x 1 thr | LAMMPS mpirun -np 2 "
               "| 2 ranks / 2 thr | 2 ranks / LAMMPS 2 |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for w in workloads:
        b = best[w]
        out.append("| %s | %s | %s | %s | %s | %s |" % (w, fmt(b["shearzone2"]), fmt(b["szranks2"]), fmt(b["lammps2"]),
                                                    ratio(b["szranks2"], b["shearzone2"]), ratio(b["szranks2"], b["lammps2"])))
if any(best[w]["szcpu0"] for w in workloads):
    out.append("")
    # Per repeat, not the best of each column: the two pinned runs of one
    # repeat follow each other, so they share the VM's phase; the best of
    # each column can come from different repeats and phases.
    out.append("| workload | repeat | 1 thread on vCPU 0 | 1 thread on vCPU 1 | slower / faster | (vCPU 0 + vCPU 1) / faster |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for w in workloads:
        by_rep = {}
        for c in (0, 1):
            for r in runs[w].get("szcpu%d" % c, []):
                by_rep.setdefault(r["repeat"], {})[c] = r["particle_steps_per_second"]
        for rep in sorted(by_rep):
            c0, c1 = by_rep[rep].get(0), by_rep[rep].get(1)
            if c0 and c1:
                out.append("| %s | %d | %s | %s | %.2f | %.2f |" % (w, rep, fmt(c0), fmt(c1), min(c0, c1) / max(c0, c1),
                                                             (c0 + c1) / max(c0, c1)))
out.append("")
out.append("Issue #6 reference (another machine): hard LAMMPS 3.2 M / 5.7 M, LIGGGHTS 2.8 M / 4.6 M; "
           "soft LAMMPS 2.7 M / 4.8 M, LIGGGHTS 2.3 M / 3.4 M (1 / 2 procs).")
out.append("")
out.append("- machine: %s, %s cores (nproc); load average %s at the start, %s at the end"
           % (E["CPU"] or "?", E["NPROC"], E["LOAD0"], E["LOAD1"]))
out.append("- shearzone: %s; LAMMPS: %s (bench/lammps/anchor.in); LIGGGHTS: %s (bench/liggghts/anchor.in); MPI: %s"
           % (E["SZV"], E["LMPV"] or "?", E["LIGV"] or "?", E["MPIV"] or "?"))
out.append("- ceiling/sz1: two independent 1-thread shearzone runs at once, their summed rate over one run alone "
           "(best of %s): what perfect 2-thread scaling could reach on this machine" % E["REPEAT"])
out.append("- vCPU table: one 1-thread run pinned to each vCPU (taskset), one after the other, per repeat; the last "
           "column is what perfect 2-thread scaling could reach over a 1-thread run on the faster vCPU in that repeat")
out.append("- peers: particle-steps/s = atoms x steps / \"Loop time\"; 2 = mpirun -np 2. shearzone: `shearzone bench --json`, "
           "2 = 2 OpenMP threads. Same bed (shearzone's settled state), same dt and skin.")
try:
    if float(E["LOAD0"].split()[0]) > 0.5 * float(E["NPROC"]):
        out.append("- **the machine was busy when this started: the numbers, above all the 2-core ones, are not representative**")
except ValueError:
    pass
text = "\n".join(out) + "\n"
open(md_path, "w").write(text)
json.dump({"steps": int(E["STEPS"]), "repeat": int(E["REPEAT"]), "machine": {"cpu": E["CPU"], "nproc": int(E["NPROC"]),
           "load_average_start": E["LOAD0"], "load_average_end": E["LOAD1"]},
           "versions": {"shearzone": E["SZV"], "lammps": E["LMPV"], "liggghts": E["LIGV"], "mpi": E["MPIV"]},
           "workloads": workloads, "best": best, "runs": runs}, open(json_path, "w"), indent=2)
sys.stdout.write(text)
EOF
# Issue #6's targets on this run, and for each one not met what limits it
# (the machine's 2-core ceiling, each vCPU alone, the phases of the step).
targets=$(python3 bench/compare_targets.py "$WORK/compare.json" --json "$WORK/targets.json") \
  || die "checking the targets failed (bench/compare_targets.py $WORK/compare.json)"
printf '\n%s\n' "$targets" >> "$WORK/compare.md"
printf '\n%s\n' "$targets"
echo "compare.sh: table in $WORK/compare.md, raw numbers in $WORK/compare.json, targets in $WORK/targets.json" >&2
