#!/usr/bin/env python3
"""End-to-end MPI runs of the tiny test cell (tests/cli/tiny.toml, its wedge
widened to 120 degrees so that 4 ranks fit in angular sectors, except in
--case cut), compared
with one process (docs/mpi.md). The expected digest is not a constant: it is
the final_state_digest of the same config run by one plain process (no
mpirun), which every rank count and thread count must reproduce bit for bit.

  mpi_runs.py --binary build/shearzone --mpirun mpirun --case digests [--layouts 1x1,2x1,...]
      1 process; mpirun -np 1, 2, 3, 4 with 1 thread; -np 2 with 2 threads
      (--layouts: which of them, RANKSxTHREADS)
  mpi_runs.py ... --case resume
      3 ranks to lambda 0.2, resumed to 0.4 on 2 ranks, and a copy on 1
      process: both equal the uninterrupted 1-process run
  mpi_runs.py ... --case signal
      SIGTERM to mpirun (3 ranks) mid-shear: the ranks stop at one step and
      rank 0 writes a checkpoint; resumed
      on 2 ranks it ends as the uninterrupted run
  mpi_runs.py ... --case die
      SIGKILL to one of 3 ranks: mpirun ends the run with an error; the
      newest checkpoint resumes (one process) to the uninterrupted end

  mpi_runs.py ... --case cut
      the tiny cell at its own 90 degrees on 4 ranks, where angular sectors
      are too thin: radial bands x sectors (the log says which), the digest
      of one process at 90 degrees
  mpi_runs.py ... --case rebalance
      3 ranks with SHZ_REBALANCE_AT=1 (rebalance whenever the counts
      differ): the log counts the rebalances (> 0), the digest is one
      process's

  mpi_runs.py ... --case study
      one case of a two-case study run by `study --case-index` on 2 ranks
      (the Slurm array's task with [slurm] ranks = 2) ends on the digest of
      the same case run by one process, and is archived once; a study
      without --case-index is refused on ranks

  mpi_runs.py ... --case bench
      `bench` of the tiny cell on 2 ranks: one JSON object (rank 0 alone
      prints), the digest of the same bench on one process, the ranks'
      traffic; on 2 ranks a --state bed is prepared and written once

  mpi_runs.py ... --case pvtu
      snapshots on 3 ranks with output.vtu_pieces_from = 0: a .pvtu per
      snapshot and 3 pieces whose arrays, concatenated, are the one-process
      .vtu's bit for bit; on 2 ranks below the threshold, one .vtu each

Exit status 0: passed; otherwise the failing check (the work dir is kept).
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TINY = os.path.join(HERE, "..", "cli", "tiny.toml")
LAMBDA = 0.3


def fail(msg):
    raise SystemExit("mpi_runs: FAILED: " + msg)


def env():
    e = dict(os.environ)
    # mpirun refuses root without these; harmless for a normal user.
    e["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    e["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    e["OMPI_MCA_rmaps_base_oversubscribe"] = "1"
    # Waiting ranks yield the core (this machine is shared; docs/mpi.md).
    e["OMPI_MCA_mpi_yield_when_idle"] = "1"
    return e


def mpi(args, ranks, export=()):
    x = []
    for name in export:
        x += ["-x", name]
    return [args.mpirun, "--oversubscribe", "--bind-to", "none"] + x + ["-np", str(ranks)]


def run(cmd, timeout=300, extra=None):
    t0 = time.time()
    e = env()
    e.update(extra or {})
    r = subprocess.run(cmd, env=e, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout, text=True)
    print("%6.1f s  rc %d  %s" % (time.time() - t0, r.returncode, " ".join(cmd)), flush=True)
    if r.returncode != 0:
        print(r.stdout[-3000:])
    return r


def digest(d):
    with open(os.path.join(d, "results.json")) as f:
        return json.load(f)["final_state_digest"]


def sets(lam, wedge=120):
    # The 90-degree tiny cell fits 3 ranks in angular sectors, 4 with radial
    # bands (docs/mpi.md, "Limits"); 120 degrees fit 4 in sectors.
    return ["--set", "run.lambda_end=%g" % lam, "--set", "cell.wedge_angle=%g" % wedge, "--quiet"]


def shear(args, work, name, ranks=0, threads=1, lam=LAMBDA, wedge=120, extra=None, more=()):
    # extra: environment variables; more: further command-line arguments
    d = os.path.join(work, name)
    cmd = ([] if ranks == 0 else mpi(args, ranks, sorted(extra or {}))) + [
        args.binary, "run", TINY, "--out", d, "--threads", str(threads)]
    r = run(cmd + sets(lam, wedge) + list(more), extra=extra)
    if r.returncode != 0:
        fail("%s exited %d" % (name, r.returncode))
    return d


def resume(args, d, ranks, lam=LAMBDA):
    cmd = ([] if ranks == 0 else mpi(args, ranks)) + [args.binary, "resume", d, "--threads", "1"]
    r = run(cmd + ["--set", "run.lambda_end=%g" % lam, "--quiet"])
    if r.returncode != 0:
        fail("resume of %s on %d ranks exited %d" % (d, ranks, r.returncode))


# What a run writes that must be the one process's byte for byte (item 5 of
# issue #29): the tables, the fields and the last snapshot; results.json
# apart from the clocks and the thread count.
SAME_FILES = ["timeseries.csv", "fields.csv", "profile.csv", "segregation.csv", "evolution.csv", "blocks.csv",
              os.path.join("snapshots", "snap_000001.vtu")]
CLOCK_KEYS = {"wall_seconds", "shear_wall_seconds", "particle_steps_per_second", "threads", "source_version"}


def expect_same_outputs(one, other, what):
    checked = 0
    for name in SAME_FILES:
        a, b = os.path.join(one, name), os.path.join(other, name)
        if not os.path.exists(a):
            continue
        if not os.path.exists(b):
            fail("%s wrote no %s" % (what, name))
        with open(a, "rb") as fa, open(b, "rb") as fb:
            if fa.read() != fb.read():
                fail("%s: %s differs from one process's" % (what, name))
        checked += 1
    if checked < 5:
        fail("only %d of the compared outputs exist in %s" % (checked, one))

    def strip(j):
        if isinstance(j, dict):
            return {k: strip(v) for k, v in j.items() if k not in CLOCK_KEYS}
        return j
    with open(os.path.join(one, "results.json")) as fa, open(os.path.join(other, "results.json")) as fb:
        if strip(json.load(fa)) != strip(json.load(fb)):
            fail("%s: results.json differs from one process's beyond the clocks" % what)


def case_digests(args, work):
    one = shear(args, work, "one")
    want = digest(one)
    print("one process: %s" % want)
    layouts = [tuple(int(v) for v in l.split("x")) for l in args.layouts.split(",")]
    for ranks, threads in layouts:
        d = shear(args, work, "r%d_t%d" % (ranks, threads), ranks, threads)
        got = digest(d)
        print("%d ranks x %d threads: %s" % (ranks, threads, got))
        if got != want:
            fail("%d ranks x %d threads end at digest %s, one process at %s" % (ranks, threads, got, want))
        expect_same_outputs(one, d, "%d ranks x %d threads" % (ranks, threads))


def traffic(d):
    # The end-of-run line with the ranks' traffic and regions (run/simulation.cpp).
    with open(os.path.join(d, "log.txt")) as f:
        lines = [l.strip() for l in f if "regions: " in l]
    if not lines:
        fail("%s/log.txt has no rank traffic line" % d)
    print(lines[-1])
    return lines[-1]


def rebalances(line):
    m = re.search(r"rebalances (\d+)", line)
    if not m:
        fail("no rebalance count in: " + line)
    return int(m.group(1))


def case_cut(args, work):
    want = digest(shear(args, work, "one", wedge=90))
    d = shear(args, work, "r4", 4, wedge=90)
    got = digest(d)
    print("90 degrees on 4 ranks: %s, one process %s" % (got, want))
    line = traffic(d)
    if "radial bands" not in line:
        fail("4 ranks at 90 degrees: not cut in r: " + line)
    if got != want:
        fail("4 ranks with radial bands end at %s, one process at %s" % (got, want))


def case_rebalance(args, work):
    want = digest(shear(args, work, "one"))
    d = shear(args, work, "r3", 3, extra={"SHZ_REBALANCE_AT": "1"})
    got = digest(d)
    n = rebalances(traffic(d))
    print("3 ranks rebalancing %d times: %s, one process %s" % (n, got, want))
    if n < 2:
        fail("SHZ_REBALANCE_AT=1: %d rebalances, want several" % n)
    if got != want:
        fail("3 ranks rebalancing end at %s, one process at %s" % (got, want))


def case_resume(args, work):
    want = digest(shear(args, work, "one"))
    d3 = shear(args, work, "r3", 3, lam=LAMBDA / 2)
    d1 = os.path.join(work, "r3_then_1")
    shutil.copytree(d3, d1)
    resume(args, d3, 2)
    resume(args, d1, 0)
    for d in (d3, d1):
        got = digest(d)
        print("%s: %s" % (os.path.basename(d), got))
        if got != want:
            fail("%s ends at %s, the uninterrupted run at %s" % (d, got, want))


def case_signal(args, work):
    lam = 1.0
    want = digest(shear(args, work, "one", lam=lam))
    d = os.path.join(work, "r3")
    cmd = mpi(args, 3) + [args.binary, "run", TINY, "--out", d, "--threads", "1"] + sets(lam)
    p = subprocess.Popen(cmd, env=env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # Into the shear phase: results.json appears at the end of the preparation.
    t0 = time.time()
    while not os.path.exists(os.path.join(d, "results.json")):
        if p.poll() is not None or time.time() - t0 > 200:
            fail("the 3-rank run ended or stalled before shearing: " + (p.communicate()[0] or "")[-2000:])
        time.sleep(0.2)
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    out = p.communicate(timeout=120)[0]
    print("SIGTERM: rc %d" % p.returncode)
    ck = [f for f in os.listdir(os.path.join(d, "checkpoints")) if f.endswith(".h5")]
    # The ranks exit 130 after rank 0's checkpoint; OpenMPI's mpirun, itself
    # signalled, exits with its own status (1 with OpenMPI 4.1), so the
    # check is the message, the checkpoint and the resume.
    if p.returncode == 0 or "checkpoint written" not in out or "interrupted at step" not in out:
        fail("SIGTERM to mpirun: exit %d, output:\n%s" % (p.returncode, out[-2000:]))
    print("checkpoints: %s" % sorted(ck))
    resume(args, d, 2, lam)
    got = digest(d)
    if got != want:
        fail("interrupted on 3 ranks, resumed on 2: %s, uninterrupted %s" % (got, want))
    print("resumed: %s" % got)


def case_die(args, work):
    want = digest(shear(args, work, "one"))
    d = os.path.join(work, "r3")
    cmd = mpi(args, 3) + [args.binary, "run", TINY, "--out", d, "--threads", "1"] + sets(2.0) + [
        "--set", "checkpoint.interval_s=0.3"]
    p = subprocess.Popen(cmd, env=env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ckdir = os.path.join(d, "checkpoints")
    t0 = time.time()
    while not (os.path.isdir(ckdir) and len([f for f in os.listdir(ckdir) if f.endswith(".h5")]) >= 2):
        if p.poll() is not None or time.time() - t0 > 200:
            fail("the 3-rank run ended or stalled before its second checkpoint")
        time.sleep(0.2)
    ranks = subprocess.run(["pgrep", "-P", str(p.pid)], stdout=subprocess.PIPE, text=True).stdout.split()
    if len(ranks) != 3:
        fail("mpirun's children: %s (want 3 ranks)" % ranks)
    os.kill(int(ranks[-1]), signal.SIGKILL)
    out = p.communicate(timeout=120)[0]
    print("one rank killed: mpirun rc %d" % p.returncode)
    if p.returncode == 0 or "exited on signal 9" not in out:
        fail("a killed rank: mpirun exit %d, output:\n%s" % (p.returncode, out[-2000:]))
    # The newest checkpoint is whole and resumes (on one process) to the
    # uninterrupted run's end.
    resume(args, d, 0, LAMBDA)
    got = digest(d)
    if got != want:
        fail("a rank killed on 3, resumed on 1: %s, uninterrupted %s" % (got, want))
    print("resumed: %s" % got)


def case_study(args, work):
    def study_file(name):
        out = os.path.join(work, name)
        p = os.path.join(work, name + ".toml")
        with open(p, "w") as f:
            f.write('base = "%s"\nout = "%s"\narchive = "%s-archive"\nX = [0]\nseeds = [5, 6]\n'
                    'set = ["run.lambda_end=%g", "analysis.lambda_window=[0.1, %g]", "cell.wedge_angle=120"]\n'
                    % (TINY, out, out, LAMBDA, LAMBDA))
        return p, out
    p1, out1 = study_file("one")
    p2, out2 = study_file("ranks")
    r = run([args.binary, "study", p1, "--case-index", "1", "--threads", "1"])
    if r.returncode != 0:
        fail("study --case-index 1 on one process exited %d" % r.returncode)
    r = run(mpi(args, 2) + [args.binary, "study", p2, "--case-index", "1", "--threads", "1"])
    if r.returncode != 0:
        fail("study --case-index 1 on 2 ranks exited %d" % r.returncode)
    want = digest(os.path.join(out1, "cases", "real_X0_s6"))
    got = digest(os.path.join(out2, "cases", "real_X0_s6"))
    print("case 1: one process %s, 2 ranks %s" % (want, got))
    if got != want:
        fail("study case on 2 ranks ends at %s, on one process at %s" % (got, want))
    with open(os.path.join(out2 + "-archive", "cases", "real_X0_s6", "results.json")) as f:
        if json.load(f)["final_state_digest"] != got:
            fail("the archived case does not hold the run's digest")
    with open(os.path.join(out2, "study.log")) as f:
        starts = [l for l in f if "starting case 1" in l]
    if len(starts) != 1:
        fail("study.log has %d 'starting case 1' lines, want 1 (rank 0 alone logs)" % len(starts))
    if os.path.exists(os.path.join(out2, "cases", "real_X0_s5")):
        fail("case 0 was touched by --case-index 1")
    r = run(mpi(args, 2) + [args.binary, "study", p2, "--list"])
    # Each rank exits 2 through MPI_Abort, which OpenMPI's mpirun reports as 1.
    if r.returncode == 0 or "only run, resume, bench and study --case-index" not in r.stdout:
        fail("study --list on 2 ranks: exit %d, want an error and the message" % r.returncode)


def case_bench(args, work):
    base = [args.binary, "bench", TINY, "--steps", "300", "--threads", "1", "--json",
            "--set", "cell.wedge_angle=120"]

    def bench(prefix, state):
        r = run(prefix + base + ["--state", state])
        if r.returncode != 0:
            fail("%s bench exited %d" % (" ".join(prefix) or "one-process", r.returncode))
        try:  # stdout only: one JSON object (mpirun merges the ranks' stdout)
            return json.JSONDecoder().raw_decode(r.stdout[r.stdout.index("{"):])[0]
        except ValueError as e:
            fail("bench stdout is not one JSON object (%s): %s" % (e, r.stdout[-500:]))

    one = bench([], os.path.join(work, "bed1.h5"))
    two_bed = os.path.join(work, "bed2.h5")
    fresh = bench(mpi(args, 2), two_bed)  # prepares the bed on both ranks, rank 0 writes it
    if not os.path.exists(two_bed):
        fail("2-rank bench did not write its --state bed")
    loaded = bench(mpi(args, 2), two_bed)
    for name, j in (("fresh", fresh), ("loaded", loaded)):
        print("%s: ranks %d, digest %s (one process %s), ghost exchange %s B/step/rank" % (
            name, j["ranks"], j["digest"], one["digest"], j["bytes_sent_per_step_and_rank"]["ghost_exchange"]))
        if j["ranks"] != 2 or one["ranks"] != 1:
            fail("bench reports ranks %d and %d, want 2 and 1" % (j["ranks"], one["ranks"]))
        if j["digest"] != one["digest"]:
            fail("%s 2-rank bench ends at %s, one process at %s" % (name, j["digest"], one["digest"]))
        if j["particles"] != one["particles"]:
            fail("2-rank bench counts %d particles, one process %d" % (j["particles"], one["particles"]))
        # Every step exchanges ghosts across two sector faces: some bytes, each way.
        if not j["bytes_sent_per_step_and_rank"]["ghost_exchange"]["mean"] > 0:
            fail("2-rank bench reports no ghost exchange")
        # The cell stays distributed over the steps: the two ranks' arrays
        # together are one process's plus the ghosts' (43 % of this small
        # bed's particles), not the whole cell on each rank (>= 2x).
        ratio = j["engine_bytes_per_particle"] / one["engine_bytes_per_particle"]
        print("%s: engine arrays on 2 ranks, summed: %.2f x one process's" % (name, ratio))
        if not 1.0 < ratio < 2.0:
            fail("2 ranks hold %.2f x one process's engine arrays: not one cell split in two" % ratio)
        if j["bytes_sent_per_step_and_rank"]["whole_cell_gathers"]["mean"] != 0:
            fail("the timed steps gathered the whole cell")
    if not loaded["bed"]["loaded_from_state"] or fresh["bed"]["loaded_from_state"]:
        fail("the second 2-rank bench did not load the bed the first one wrote")


def read_vtu(path):
    """{name: raw bytes} of a .vtu's appended arrays and its ascii field data,
    for shearzone's own layout (src/io/vtu_writer.cpp: raw appended data, a
    UInt64 byte count before each array); no numpy on every test machine."""
    import re
    import struct
    data = open(path, "rb").read()
    app = data.index(b"<AppendedData")
    base = data.index(b"_", app) + 1
    head = data[:app].decode()
    arrays = {}
    for m in re.finditer(r'<DataArray ([^>]*)format="appended" offset="(\d+)"', head):
        name = re.search(r'Name="([^"]*)"', m.group(1)).group(1)
        off = base + int(m.group(2))
        (n,) = struct.unpack("<Q", data[off:off + 8])
        arrays[name] = data[off + 8:off + 8 + n]
    fields = dict(re.findall(r'Name="(TimeValue|lambda)" NumberOfTuples="1" format="ascii">([^<]*)<', head))
    return arrays, fields


def snapshots(d):
    """The files snapshots.pvd lists, and each one's pieces count, arrays
    (a .pvtu's: its pieces', concatenated in order) and field data."""
    import re
    import xml.etree.ElementTree as ET
    names, contents = [], []
    for ds in ET.parse(os.path.join(d, "snapshots.pvd")).getroot().iter("DataSet"):
        f = os.path.join(d, ds.get("file"))
        names.append(ds.get("file"))
        files = [f]
        if f.endswith(".pvtu"):
            files = [os.path.join(os.path.dirname(f), p) for p in re.findall(r'<Piece Source="([^"]*)"/>', open(f).read())]
        arrays, fields = {}, None
        for part in files:
            a, fd = read_vtu(part)
            fields = fields or fd
            for name, raw in a.items():
                if name not in ("connectivity", "offsets", "types"):  # per piece, by construction
                    arrays[name] = arrays.get(name, b"") + raw
        contents.append((len(files), arrays, fields))
    return names, contents


def case_pvtu(args, work):
    snap = ["--set", "output.snapshot_interval=0.1"]
    one = shear(args, work, "one", more=snap)
    pieces = shear(args, work, "r3_pieces", 3, more=snap + ["--set", "output.vtu_pieces_from=0"])
    whole = shear(args, work, "r2_whole", 2, more=snap)  # the tiny cell is below the default threshold
    want = digest(one)
    for d in (pieces, whole):
        if digest(d) != want:
            fail("%s ends at %s, one process at %s" % (d, digest(d), want))
    names1, snaps1 = snapshots(one)
    names3, snaps3 = snapshots(pieces)
    names2, _ = snapshots(whole)
    print("one process: %s\n3 ranks in pieces: %s\n2 ranks whole: %s" % (names1, names3, names2))
    if names2 != names1:
        fail("2 ranks below output.vtu_pieces_from list %s, one process %s" % (names2, names1))
    if [n.replace(".pvtu", ".vtu") for n in names3] != names1:
        fail("3 ranks in pieces list %s, want the one-process names as .pvtu" % names3)
    for k, ((n1, a1, f1), (n3, a3, f3)) in enumerate(zip(snaps1, snaps3)):
        if n3 != 3:
            fail("snapshot %d: %d pieces, want 3" % (k, n3))
        for name in ("Points", "velocity", "angular_velocity", "radius", "species", "fixed", "id"):
            if a1[name] != a3[name]:
                fail("snapshot %d: array %s of the pieces differs from the one-process .vtu" % (k, name))
        if str(f1) != str(f3):
            fail("snapshot %d: field data %s against %s" % (k, f3, f1))
    print("%d snapshots: pieces concatenated = the one-process files, array by array, bit for bit" % len(snaps1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--mpirun", default="mpirun")
    ap.add_argument("--case", choices=["digests", "resume", "signal", "die", "study", "bench", "pvtu", "cut",
                                       "rebalance"], required=True)
    ap.add_argument("--work", default=None)
    ap.add_argument("--layouts", default="1x1,2x1,3x1,4x1,2x2", help="digests: RANKSxTHREADS,...")
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="shz-mpi-")
    os.makedirs(work, exist_ok=True)
    {"digests": case_digests, "resume": case_resume, "signal": case_signal, "die": case_die,
     "study": case_study, "bench": case_bench, "pvtu": case_pvtu, "cut": case_cut,
     "rebalance": case_rebalance}[args.case](args, work)
    if args.work is None:
        shutil.rmtree(work, ignore_errors=True)
    print("mpi_runs %s: passed" % args.case)


if __name__ == "__main__":
    main()
