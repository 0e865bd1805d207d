"""Plot of bench/scaling.sh's CSV: particle-steps per second and the cost per
particle-step against N, one line per thread count."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    rows = list(csv.DictReader(open(src)))
    threads = sorted({int(r["threads"]) for r in rows})
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    rel_all = []
    for t in threads:
        rs = sorted((r for r in rows if int(r["threads"]) == t), key=lambda r: int(r["particles"]))
        n = [int(r["particles"]) for r in rs]
        ps = [float(r["particle_steps_per_second"]) / 1e6 for r in rs]
        cost = [1e9 / float(r["particle_steps_per_second"]) for r in rs]
        a.plot(n, ps, "o-", label=f"{t} thread" + ("s" if t > 1 else ""))
        rel = [c / cost[0] for c in cost]
        rel_all += rel
        b.plot(n, rel, "o-", label=f"{t} thread" + ("s" if t > 1 else ""))
    a.set_xscale("log")
    a.set_xlabel("particles N")
    a.set_ylabel("particle-steps / s  [10$^6$]")
    a.set_ylim(bottom=0)
    a.legend()
    b.set_xscale("log")
    b.set_xlabel("particles N")
    b.set_ylabel("cost per particle-step / cost at smallest N")
    b.axhline(1.2, color="grey", ls="--", lw=0.8)
    b.text(b.get_xlim()[0] * 1.1, 1.205, "+20 %", color="grey", fontsize=8, va="bottom")
    # Every point on the chart, and the limit line with room above it.
    b.set_ylim(min(0.6, min(rel_all) - 0.05), max(1.4, max(rel_all) + 0.05))
    b.legend()
    fig.tight_layout()
    fig.savefig(dst, dpi=150)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
