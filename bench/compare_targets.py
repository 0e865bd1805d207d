#!/usr/bin/env python3
"""Issue #6's targets, checked on one bench/compare.sh run.

    python3 bench/compare_targets.py WORK/compare.json [--json OUT.json]

Reads the run's compare.json (written by bench/compare.sh) and, through the
log paths in it, every shearzone run's own `shearzone bench --json` output.
Prints a markdown section: each target with the measured value, the value it
needs and whether it is met; for each one that is not, what limits it in
this run, from the run's own measurements:

- the machine's 2-core ceiling (two independent 1-thread runs at once: no
  code can scale past what the second core gives them) and each vCPU alone;
- where the time goes, per phase of the step (`shearzone bench`'s
  seconds_per_step: contacts, integration, walls, neighbour search, other),
  1 thread against 2 threads: which phases fall short of halving, by how many
  milliseconds per step;
- the spread of this run's 1-thread runs (unpinned, pinned, paired), the
  machine's phase against the code.

--json writes the verdicts as JSON too. Exit status 0 whether or not the
targets are met (the script reports; it does not judge the run); 1 when the
input is unreadable or lacks a run a target needs.
"""
import argparse
import json
import sys

FACTOR_1T = 4.0      # 1 thread >= 4x LAMMPS on 1 process
FACTOR_2T = 4.0      # 2 threads >= 4x LAMMPS on 2 processes
SCALING_2T = 1.8     # 2 threads >= 1.8x our own 1 thread
BYTES_LIMIT = 1024   # engine bytes per particle, contact histories included
PHASES = ["contacts", "integration", "walls", "neighbour_search", "other"]


def fail(msg):
    sys.stderr.write("compare_targets.py: %s\n" % msg)
    sys.exit(1)


def bench_json(path):
    """A `shearzone bench --json` output (anything before the first '{' skipped)."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        fail("cannot read %s: %s" % (path, e))
    i = text.find("{")
    if i < 0:
        fail("no JSON object in %s" % path)
    return json.JSONDecoder().raw_decode(text[i:])[0]


def mps(x):
    return "%.2f M" % (x / 1e6)


def best_run(runs):
    return max(runs, key=lambda r: r["particle_steps_per_second"]) if runs else None


def phase_excess(one, two):
    """Per phase: ms per step on 1 and 2 threads, and the 2-thread time above
    an ideal halving of the 1-thread one (what the phase loses to 2 threads)."""
    s1, s2 = one["seconds_per_step"], two["seconds_per_step"]
    rows = []
    for p in PHASES:
        a, b = s1.get(p, 0.0), s2.get(p, 0.0)
        rows.append((p, 1e3 * a, 1e3 * b, 1e3 * (b - 0.5 * a)))
    return rows


def check(doc):
    runs, best = doc["runs"], doc["best"]
    out, verdicts = [], []
    out.append("### Issue #6 targets in this run")
    out.append("")
    out.append("| workload | target | measured | needed | met |")
    out.append("|---|---|---:|---:|---|")
    limits = []
    for w in [w for w in doc.get("workloads", list(runs)) if w in runs]:
        r, b = runs[w], best[w]
        one = best_run(r.get("shearzone1", []))
        two = best_run(r.get("shearzone2", []))
        if one is None or two is None:
            fail("%s: no shearzone 1- and 2-thread runs" % w)
        j1, j2 = bench_json(one["log"]), bench_json(two["log"])
        sz1, sz2 = one["particle_steps_per_second"], two["particle_steps_per_second"]
        ceiling = b.get("szpair2")
        singles = [x["particle_steps_per_second"] for c in ("shearzone1", "szcpu0", "szcpu1") for x in r.get(c, [])]
        pair_members = []
        for x in r.get("szpair2", []):
            for part in x["info"].split(","):
                k, _, v = part.partition("=")
                if k in ("a", "b"):
                    pair_members.append(float(v))

        def row(key, target, measured, needed, met, detail=None):
            verdicts.append({"workload": w, "id": key, "target": target, "measured": measured, "needed": needed, "met": met})
            out.append("| %s | %s | %s | %s | %s |" % (w, target, measured, needed, "yes" if met else "**no**"))
            if not met and detail:
                limits.append("- **%s, %s** (%s, needs %s): %s" % (w, target, measured, needed, detail))

        lmp1, lmp2 = b.get("lammps1"), b.get("lammps2")
        if lmp1:
            need = FACTOR_1T * lmp1
            spread = "this run's 1-thread runs (unpinned and pinned to either vCPU) gave %s to %s" % (
                mps(min(singles)), mps(max(singles)))
            best_single = max(singles)
            if best_single >= need:
                why = ("%s; the best of them would meet it (%.2f×), so the shortfall is the machine's phase "
                       "during the run that counts, not the code" % (spread, best_single / lmp1))
            else:
                why = "%s, every one below %s: the code. %s" % (spread, mps(need), profile_1t(j1))
            row("1t_vs_lammps1", "1 thread ≥ 4× LAMMPS 1 process", "%.2f× (%s)" % (sz1 / lmp1, mps(sz1)),
                "%s" % mps(need), sz1 >= need, why)
        s = sz2 / sz1
        why = scaling_limit(sz1, sz2, ceiling, r, pair_members, j1, j2)
        row("2t_vs_1t", "2 threads ≥ 1.8× our 1 thread", "%.2f×" % s, "%.2f×" % SCALING_2T, s >= SCALING_2T, why)
        if lmp2:
            need = FACTOR_2T * lmp2
            why = "needs %.2f× our 1-thread rate; " % (need / sz1)
            if ceiling:
                why += ("two independent 1-thread runs at once reached %s, %s it (%.2f× LAMMPS 2)" % (
                    mps(ceiling), "above" if ceiling >= need else "below", ceiling / lmp2))
                why += "; see the 2-thread scaling row for the rest"
            row("2t_vs_lammps2", "2 threads ≥ 4× LAMMPS 2 processes", "%.2f× (%s)" % (sz2 / lmp2, mps(sz2)), mps(need), sz2 >= need, why)
        all_jsons = [bench_json(x["log"]) for c in ("shearzone1", "shearzone2", "szcpu0", "szcpu1") for x in r.get(c, [])]
        worst = max(j.get("engine_bytes_per_particle", float("inf")) for j in all_jsons)
        row("memory", "≤ 1 KiB per particle (engine arrays, contact histories included)", "%.0f B" % worst, "%d B" % BYTES_LIMIT,
            worst <= BYTES_LIMIT, "the engine's arrays per particle in the largest of %d runs" % len(all_jsons))
        digests = sorted({j.get("digest", "?") for j in all_jsons})
        threads = sorted({int(j.get("threads", 0)) for j in all_jsons})
        # The bed's own digest (bench's bed.digest, before the timed steps):
        # runs that end apart on two machines or commits may have timed
        # different beds (a cached --state is reused whatever code made it).
        beds = sorted({(j.get("bed") or {}).get("digest", "?") for j in all_jsons})
        row("digest", "same digest on every thread count", "%d runs on %s thread(s): %s (bed %s)" % (
            len(all_jsons), "/".join(str(t) for t in threads), ", ".join(digests), ", ".join(beds)), "one digest",
            len(digests) == 1 and "?" not in digests, "the runs ended on different states: a determinism bug")
    out.append("")
    if limits:
        out.append("What limits the targets not met, measured in this run:")
        out.append("")
        out.extend(limits)
        out.append("")
    return "\n".join(out) + "\n", verdicts


def profile_1t(j1):
    s = j1["seconds_per_step"]
    total = s.get("total") or sum(s.get(p, 0.0) for p in PHASES)
    parts = ", ".join("%s %.0f %%" % (p.replace("_", " "), 100 * s.get(p, 0.0) / total) for p in PHASES)
    return "The step on 1 thread (%.3f ms): %s." % (1e3 * total, parts)


def scaling_limit(sz1, sz2, ceiling, r, pair_members, j1, j2):
    parts = []
    if ceiling:
        parts.append("two independent 1-thread runs at once (no shared data, no synchronisation) reached %.2f× one "
                     "run alone: the most any code could get from the second vCPU in this run%s; our 2 threads "
                     "reached %.0f %% of that" % (ceiling / sz1, " (members %s)" % " + ".join(mps(m) for m in pair_members)
                                                    if pair_members else "", 100 * sz2 / ceiling))
    by_rep = {}
    for c in (0, 1):
        for x in r.get("szcpu%d" % c, []):
            by_rep.setdefault(x["repeat"], {})[c] = x["particle_steps_per_second"]
    bounds = ["%.2f×" % ((v[0] + v[1]) / max(v[0], v[1])) for _, v in sorted(by_rep.items()) if 0 in v and 1 in v]
    if bounds:
        parts.append("each vCPU alone, one after the other, bounds perfect scaling at %s" % ", ".join(bounds))
    rows = phase_excess(j1, j2)
    lost = sorted(rows, key=lambda t: -t[3])
    total_lost = sum(t[3] for t in rows)
    s1, s2 = sum(t[1] for t in rows), sum(t[2] for t in rows)
    parts.append("per phase, ms per step on 1 → 2 threads (time above an ideal halving): " + ", ".join(
        "%s %.3f → %.3f (%+.3f)" % (p.replace("_", " "), a, b, e) for p, a, b, e in lost) +
        "; %.3f ms per step above halving in all, which is what separates %.2f× from 2×" % (
            total_lost, s1 / s2 if s2 > 0 else 0.0))
    return "; ".join(parts) + "."


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("compare_json")
    ap.add_argument("--json", dest="json_out")
    a = ap.parse_args()
    try:
        with open(a.compare_json) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        fail("cannot read %s: %s" % (a.compare_json, e))
    for k in ("runs", "best"):
        if k not in doc:
            fail("%s lacks '%s' (not a compare.sh output?)" % (a.compare_json, k))
    text, verdicts = check(doc)
    if a.json_out:
        with open(a.json_out, "w") as f:
            json.dump({"targets": verdicts}, f, indent=2)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
