#!/usr/bin/env python3
"""Soak test of checkpoint/resume (issue 31): a run killed with SIGKILL at 5
moments and resumed each time ends bit-identical to the uninterrupted run.

The case is tests/cli/tiny.toml sheared to lambda = 10 (--small: 1), with a
longer settling and checkpoints every 0.1 s of wall time. The kills, in this
order (the moments drawn at random from --seed):

  1. during settling, after its first checkpoint;
  2. during a checkpoint write: the run stops itself (SIGSTOP) half way
     through writing one (SHZ_FAULT_INJECT=STOP:..., docs/running.md) and is
     killed there, leaving a half-written temp file;
  3-5. in the shear phase, at random lambdas.

After each kill `shearzone info DIR --json` must say "died" (the kernel
dropped the run's lock); after the last resume the final_state_digest,
timeseries.csv, fields.csv, profile.csv and segregation.csv must equal the
uninterrupted run's byte for byte, and no temp file may be left.

  python3 scripts/soak_resume.py --binary build/shearzone           # full: lambda 10
  python3 scripts/soak_resume.py --binary build/shearzone --small   # as in make test

Exit status 0: passed; 1: a check failed (the work directory is kept).
"""
import argparse
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TINY = os.path.join(HERE, "..", "tests", "cli", "tiny.toml")
COMPARED = ["timeseries.csv", "fields.csv", "profile.csv", "segregation.csv"]


def fail(msg):
    raise SystemExit("soak: FAILED: " + msg)


def settings(lam):
    return ["--set", "run.lambda_end=%g" % lam, "--set", "prepare.settle_min_time=1.5",
            "--set", "checkpoint.interval_s=0.1", "--quiet", "--threads", "1"]


def read(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except FileNotFoundError:
        return b""


def digest(d):
    try:
        with open(os.path.join(d, "results.json")) as f:
            return json.load(f).get("final_state_digest", "")
    except (FileNotFoundError, ValueError):
        return ""


def checkpoints(d):
    c = os.path.join(d, "checkpoints")
    return sorted(n for n in os.listdir(c) if n.startswith("ckpt_") and n.endswith(".h5")) if os.path.isdir(c) else []


def temp_files(d):
    return [os.path.join(r, n) for r, _, names in os.walk(d) for n in names
            if ".tmp." in n and n.rsplit(".tmp.", 1)[1].isdigit()]


def settled(d):
    return b"settled after" in read(os.path.join(d, "log.txt"))


def last_lambda(d):
    """lambda of the last complete row of timeseries.csv (0 if none)."""
    text = read(os.path.join(d, "timeseries.csv"))
    lines = text.split(b"\n")[1:-1]  # header; a torn last line has no '\n'
    try:
        return float(lines[-1].split(b",")[1]) if lines else 0.0
    except (IndexError, ValueError):
        return 0.0


class Session:
    """One shearzone process, with its output in `log`."""

    def __init__(self, args, log, env=None):
        self.log = log
        with open(log, "ab") as out:
            self.p = subprocess.Popen(args, stdout=out, stderr=subprocess.STDOUT, env=env)
        self.status = None

    def alive(self):
        if self.status is None:
            pid, st = os.waitpid(self.p.pid, os.WNOHANG)
            if pid:
                self.status = st
        return self.status is None

    def wait_stopped(self, timeout):
        """True once the process has stopped itself (SIGSTOP)."""
        t0 = time.time()
        while time.time() - t0 < timeout:
            pid, st = os.waitpid(self.p.pid, os.WUNTRACED | os.WNOHANG)
            if pid and os.WIFSTOPPED(st):
                return True
            if pid:
                self.status = st
                return False
            time.sleep(0.005)
        return False

    def kill(self):
        os.kill(self.p.pid, signal.SIGKILL)
        if self.status is None:
            _, self.status = os.waitpid(self.p.pid, 0)
        self.p.returncode = 0  # reaped here; keeps Popen from waiting again
        return os.WIFSIGNALED(self.status) and os.WTERMSIG(self.status) == signal.SIGKILL

    def wait(self):
        if self.status is None:
            _, self.status = os.waitpid(self.p.pid, 0)
        self.p.returncode = 0
        return os.WEXITSTATUS(self.status) if os.WIFEXITED(self.status) else 128 + os.WTERMSIG(self.status)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", default=os.path.join(HERE, "..", "build", "shearzone"))
    ap.add_argument("--lambda", dest="lam", type=float, default=10.0, help="run.lambda_end (default 10)")
    ap.add_argument("--small", action="store_true", help="lambda 1: the size run by make test")
    ap.add_argument("--seed", type=int, default=None, help="seed of the kill moments (default: random)")
    ap.add_argument("--workdir", default=None, help="where the two runs go (default: a new temp dir)")
    ap.add_argument("--keep", action="store_true", help="keep the work directory")
    a = ap.parse_args()
    lam = 1.0 if a.small else a.lam
    seed = a.seed if a.seed is not None else random.SystemRandom().randrange(1 << 30)
    rng = random.Random(seed)
    exe = os.path.abspath(a.binary)
    work = a.workdir or tempfile.mkdtemp(prefix="shz_soak_")
    os.makedirs(work, exist_ok=True)
    ref, run = os.path.join(work, "reference"), os.path.join(work, "soaked")
    log = os.path.join(work, "soak.log")
    print("soak: lambda %g, seed %d, in %s" % (lam, seed, work), flush=True)
    t_start = time.time()
    ok = False
    try:
        for d in (ref, run):
            shutil.rmtree(d, ignore_errors=True)
        r = Session([exe, "run", TINY, "--out", ref] + settings(lam), log)
        if r.wait() != 0 or not digest(ref):
            fail("the reference run failed; see " + log)
        print("soak: reference digest %s (%.1f s)" % (digest(ref), time.time() - t_start), flush=True)

        def died_check(what):
            info = subprocess.run([exe, "info", run, "--json"], capture_output=True, text=True)
            state = json.loads(info.stdout)
            if state["state"] != "died" or state["locked_by"] is not None:
                fail("after the kill %s, info says %s" % (what, info.stdout))
            if digest(run):
                fail("the run had finished before the kill " + what)
            print("soak: killed %s; newest checkpoint %s" % (what, checkpoints(run)[-1] if checkpoints(run) else "none"),
                  flush=True)

        # 1. During settling, after its first checkpoint.
        for attempt in range(3):
            shutil.rmtree(run, ignore_errors=True)
            s = Session([exe, "run", TINY, "--out", run] + settings(lam), log)
            while s.alive() and not checkpoints(run):
                time.sleep(0.005)
            time.sleep(rng.uniform(0, 0.3))
            if s.alive():
                os.kill(s.p.pid, signal.SIGSTOP)  # frozen where it was: then see which phase that is
            if s.alive() and not settled(run):
                if not s.kill():
                    fail("the settling run did not die of SIGKILL")
                break
            s.kill() if s.alive() else s.wait()
            print("soak: settling ended before the kill; starting over (attempt %d)" % (attempt + 1), flush=True)
        else:
            fail("could not kill the run during settling in 3 attempts")
        died_check("1/5 during settling")

        # 2. In the middle of a checkpoint write.
        env = dict(os.environ, SHZ_FAULT_INJECT="STOP:checkpoints/ckpt_:%d" % rng.randrange(3))
        s = Session([exe, "resume", run, "--quiet", "--threads", "1"], log, env)
        if not s.wait_stopped(600):
            fail("the resume did not stop in a checkpoint write (exit status %s)" % s.status)
        half = [f for f in temp_files(run) if "/checkpoints/" in f]
        if not half:
            fail("stopped in a checkpoint write, but no temp file is there")
        if not s.kill():
            fail("the resume did not die of SIGKILL")
        died_check("2/5 during the write of %s" % os.path.basename(half[0]))

        # 3-5. In the shear phase, at random lambdas, one in each third of
        # (0.1, 0.9) lambda_end, and always after the resumed session has
        # started shearing again (it first cuts timeseries.csv back to its
        # checkpoint and logs its start).
        targets = [lam * (0.1 + 0.8 * (k + rng.random()) / 3) for k in range(3)]
        for i, target in enumerate(targets):
            sessions = read(os.path.join(run, "log.txt")).count(b"shearzone resume (source")
            s = Session([exe, "resume", run, "--quiet", "--threads", "1"], log)
            while s.alive() and read(os.path.join(run, "log.txt")).count(b"shearzone resume (source") == sessions:
                time.sleep(0.002)
            target = max(target, last_lambda(run) + 0.02 * lam)
            while s.alive() and not (settled(run) and last_lambda(run) >= target):
                time.sleep(0.002)
            time.sleep(rng.uniform(0, 0.05))
            if not s.alive() or not s.kill():
                fail("the resume ended before the kill at lambda %.3f; see %s" % (target, log))
            died_check("%d/5 in the shear phase at lambda %.3f" % (i + 3, last_lambda(run)))

        s = Session([exe, "resume", run, "--quiet", "--threads", "1"], log)
        if s.wait() != 0:
            fail("the last resume failed; see " + log)
        if digest(run) != digest(ref):
            fail("final_state_digest %s differs from the uninterrupted run's %s" % (digest(run), digest(ref)))
        for f in COMPARED:
            if read(os.path.join(run, f)) != read(os.path.join(ref, f)):
                fail(f + " differs from the uninterrupted run's")
        if temp_files(run):
            fail("temp files left: %s" % temp_files(run))
        with open(os.path.join(run, "results.json")) as f:
            if json.load(f).get("status") != "finished":
                fail("results.json status is not 'finished'")
        print("soak: passed: 5 SIGKILLs, 5 resumes, final_state_digest %s and %s equal to the uninterrupted run's "
              "(%.1f s)" % (digest(run), ", ".join(COMPARED), time.time() - t_start), flush=True)
        ok = True
    finally:
        if ok and not a.keep and not a.workdir:
            shutil.rmtree(work, ignore_errors=True)
        elif not ok:
            print("soak: work directory kept: " + work, file=sys.stderr)


if __name__ == "__main__":
    main()
