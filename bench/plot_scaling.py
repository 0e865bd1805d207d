"""Plot of bench/scaling.sh's CSV: particle-steps per second and the cost per
particle-step against N, one line per thread count.

A CSV that also has a `pass` column (several passes of the script, their
rows concatenated) gets one thin line per pass, thread count and pinned CPU,
each pass's cost taken relative to its own smallest cell (the cells of one
pass ran minutes apart, the passes further apart, and this VM's speed drifts
between them), and a thick line through the medians per N."""
import csv
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def label(threads, cpu):
    s = f"{threads} thread" + ("s" if threads > 1 else "")
    return s + (f", pinned to CPU {cpu}" if cpu else "")


def main(src, dst):
    rows = list(csv.DictReader(open(src)))
    groups = {}
    for r in rows:
        key = (int(r["threads"]), r.get("pinned_cpu") or "", r.get("pass") or "")
        groups.setdefault(key, []).append(r)
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    colours = {}
    rel_all = []
    medians = {}  # (threads, cpu) -> {N: [rel, ...]}
    for (t, cpu, p), rs in sorted(groups.items()):
        rs.sort(key=lambda r: int(r["particles"]))
        n = [int(r["particles"]) for r in rs]
        ps = [float(r["particle_steps_per_second"]) / 1e6 for r in rs]
        rel = [ps[0] / x for x in ps]
        rel_all += rel
        c = colours.setdefault((t, cpu), f"C{len(colours)}")
        thin = dict(lw=0.7, alpha=0.45) if p else {}
        first = all(k[:2] != (t, cpu) or k[2] >= p for k in groups)
        a.plot(n, ps, "o-", color=c, ms=3 if p else 5, label=label(t, cpu) if first else None, **thin)
        b.plot(n, rel, "o-", color=c, ms=3 if p else 5, label=None if p else label(t, cpu), **thin)
        for x, y in zip(n, rel):
            medians.setdefault((t, cpu), {}).setdefault(x, []).append(y)
    if any(k[2] for k in groups):
        for (t, cpu), by_n in sorted(medians.items()):
            n = sorted(by_n)
            b.plot(n, [statistics.median(by_n[x]) for x in n], "-", color=colours[(t, cpu)], lw=2.2,
                   label=label(t, cpu) + ", median")
    a.set_xscale("log")
    a.set_xlabel("particles N")
    a.set_ylabel("particle-steps / s  [10$^6$]")
    a.set_ylim(bottom=0)
    a.legend(fontsize=7)
    b.set_xscale("log")
    b.set_xlabel("particles N")
    b.set_ylabel("cost per particle-step / cost at smallest N")
    b.axhline(1.2, color="grey", ls="--", lw=0.8)
    b.text(b.get_xlim()[0] * 1.1, 1.205, "+20 %", color="grey", fontsize=8, va="bottom")
    # Every point on the chart, and the limit line with room above it.
    b.set_ylim(min(0.6, min(rel_all) - 0.05), max(1.4, max(rel_all) + 0.05))
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=150)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
