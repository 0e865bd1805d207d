#!/usr/bin/env python3
"""Strong-scaling model of one split-bottom cell on K MPI ranks (issue #29,
docs/performance.md "Strong scaling to 64 ranks: a model").

Built from measured numbers (the defaults are this machine's, each with where
it was measured) and two assumed network constants; every number can be given
on the command line. The cell is the hard benchmark anchor (bench/anchor-hard.toml:
full 360-degree cell, 15 465 spheres of 3 mm) scaled up at fixed shape and
packing to --particles, so R_o and H grow as (N / 15 465)^(1/3).

Per step and rank it adds up
  compute   t_p (owned + c_g ghosts)                       (measured t_p, c_g)
  halo      peers latency + ghosts x 72 B / bandwidth       (72 B: x, v, w)
  reduce    2 latency log2 K (the max-displacement all-reduce of every step)
  rebuild   4 all-to-alls of K messages, once per rebuild
  re-sort   N keys sorted on rank 0 every sort_every rebuilds (serial)
  collects  (today only) the whole cell gathered to rank 0 where an output
            reads it (every --collect-every steps): N x bytes into rank 0's
            link, and rank 0's assembly of the N particles (serial)
for two designs: "today" (the outputs read the whole cell on rank 0) and
"reduced" (the same without the collects: outputs reduced over the ranks).
Ghosts: a rank holds the particles within the band delta = 2 R_max + skin
outside its region's internal faces (measured: 472-485 per rank on the
anchor for 2-8 sectors, against 468 from this formula). The regions are
angular sectors, or sectors x equal-count rings (the second cut) when that
holds fewer ghosts; a region must be at least 3 diameters across.

  bench/mpi_scaling_model.py [--particles 1e6] [--max-ranks 64] [--markdown]
"""
import argparse
import math


def geometry(a):
    s = (a.particles / a.ref_particles) ** (1.0 / 3.0)
    R, H = a.ref_outer_radius * s, a.ref_height * s
    n = a.particles / (math.pi * R * R * H)  # number density
    return R, H, n


def grid_ghosts(a, R, H, n, sectors, rings):
    """Ghosts of the worst region of a sectors x rings grid (rings of equal
    count: r_j = R sqrt(j / rings)), or None when a region is thinner than
    3 diameters."""
    d, delta = a.diameter, a.ghost_band
    worst = 0.0
    for j in range(1, rings + 1):
        r0, r1 = R * math.sqrt((j - 1) / rings), R * math.sqrt(j / rings)
        if r1 - r0 < 3 * d:
            return None
        phi = 2 * math.pi / sectors
        r_mean = (2.0 / 3.0) * (r1 ** 3 - r0 ** 3) / (r1 ** 2 - r0 ** 2)
        if sectors > 1 and r_mean * phi < 3 * d:
            return None
        area = 0.0
        if sectors > 1:
            area += 2 * (r1 - r0) * H          # the two radial faces
        if j > 1:
            area += r0 * phi * H               # inner arc face
        if j < rings:
            area += r1 * phi * H               # outer arc face
        worst = max(worst, n * delta * area)
    return worst


def best_grid(a, R, H, n, K):
    best = None
    for rings in range(1, K + 1):
        if K % rings:
            continue
        g = grid_ghosts(a, R, H, n, K // rings, rings)
        if g is not None and (best is None or g < best[2]):
            best = (K // rings, rings, g)
    return best


def peers_of(K, rings):
    # sectors: the two neighbours across the radial faces; a grid: up to 8
    # (faces and corners), as the ghost band reaches across a corner too
    return min(K - 1, 2 if rings == 1 else 8)


def step_time(a, K, grid, today):
    N = a.particles
    tp, alpha, beta = a.ns_per_particle_step * 1e-9, a.latency, a.bandwidth
    if K == 1:
        return {"compute": tp * N, "halo": 0.0, "reduce": 0.0, "rebuild": 0.0, "sort": 0.0, "gather": 0.0}
    sectors, rings, G = grid
    spr = a.steps_per_rebuild
    t = {
        "compute": tp * (N / K + a.ghost_cost * G),
        "halo": peers_of(K, rings) * alpha + G * a.bytes_per_ghost / beta,
        "reduce": 2 * alpha * math.ceil(math.log2(K)),
        "rebuild": 4 * K * alpha / spr,
        "sort": (N * a.sort_ns_per_key * 1e-9 + N * 24 / beta + 2 * alpha * math.ceil(math.log2(K)))
        / (a.sort_every * spr),
        "gather": 0.0,
    }
    if today:
        t["gather"] = (N * a.gather_bytes_per_particle * (K - 1) / K / beta
                       + N * a.collect_ns_per_particle * 1e-9) / a.collect_every
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--particles", type=float, default=1e6)
    ap.add_argument("--max-ranks", type=int, default=64)
    ap.add_argument("--ref-particles", type=float, default=15465, help="the hard anchor's N")
    ap.add_argument("--ref-outer-radius", type=float, default=0.075, help="m, the anchor's R_o")
    ap.add_argument("--ref-height", type=float, default=0.0225, help="m, the anchor's settled filling height")
    ap.add_argument("--diameter", type=float, default=3e-3, help="m, the mean particle diameter")
    ap.add_argument("--ghost-band", type=float, default=3.568e-3,
                    help="m, 2 R_max + skin (+0.1 %%): 2 x 1.62 mm + 0.324 mm for the anchor")
    ap.add_argument("--ns-per-particle-step", type=float, default=70.3,
                    help="one thread, large cell (docs/performance.md, Scaling: 199 679 particles)")
    ap.add_argument("--ghost-cost", type=float, default=1.0,
                    help="a ghost's cost over an owned particle's (measured: docs/performance.md)")
    ap.add_argument("--bytes-per-ghost", type=float, default=72.0, help="x, v, w per step")
    ap.add_argument("--steps-per-rebuild", type=float, default=280.0,
                    help="measured: bench of the hard anchor, 5000 steps, 18 rebuilds")
    ap.add_argument("--sort-every", type=float, default=20.0, help="rebuilds between re-sorts (run.sort_every)")
    ap.add_argument("--sort-ns-per-key", type=float, default=106.0,
                    help="std::sort of 1e6 (code, index) keys on this machine")
    ap.add_argument("--collect-every", type=float, default=815.0,
                    help="mean steps between the outputs that gather the cell to rank 0 (the paper's protocol, "
                         "configs/study-protocol.toml: a timeseries row every 1 400 steps, evolution samples "
                         "every 3 500, and 600 samples over the last fifth, one per 467 steps)")
    ap.add_argument("--gather-bytes-per-particle", type=float, default=700.0,
                    help="bytes per particle per gather (measured: bench on 2-8 ranks)")
    ap.add_argument("--collect-ns-per-particle", type=float, default=2000.0,
                    help="one gather to rank 0 per particle of the cell (measured: bench gather_to_root_seconds "
                         "on 2 ranks, 1.7-3.4 us for the hard and soft anchors)")
    ap.add_argument("--latency", type=float, default=2e-6, help="s per message (assumed: InfiniBand-class)")
    ap.add_argument("--bandwidth", type=float, default=10e9, help="B/s per rank (assumed: 100 Gb/s-class)")
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()

    R, H, n = geometry(a)
    print("cell: N = %.3g, R_o = %.0f mm, H = %.0f mm (the hard anchor scaled), t_p = %.1f ns, "
          "latency %.1f us, bandwidth %.0f GB/s" % (a.particles, R * 1e3, H * 1e3, a.ns_per_particle_step,
                                                    a.latency * 1e6, a.bandwidth / 1e9))
    t1 = step_time(a, 1, None, False)["compute"]
    ks = [k for k in (1, 2, 4, 8, 16, 32, 64, 128, 256) if k <= a.max_ranks]
    head = ["K", "grid", "owned", "ghosts", "compute ms", "comm ms", "re-sort ms", "gathers ms",
            "today: speed-up", "eff.", "reduced: speed-up", "eff."]
    rows, limits = [], {}
    for K in ks:
        grid = (1, 1, 0.0) if K == 1 else best_grid(a, R, H, n, K)
        if grid is None:
            rows.append([str(K), "none fits"] + ["–"] * (len(head) - 2))
            continue
        s1, dec = step_time(a, K, grid, True), step_time(a, K, grid, False)
        T1, T2 = sum(s1.values()), sum(dec.values())
        comm = dec["halo"] + dec["reduce"] + dec["rebuild"]
        for name, T in (("today", T1), ("reduced", T2)):
            if t1 / (K * T) < 0.5 and name not in limits:
                limits[name] = K
        rows.append([str(K), "%d x %d" % grid[:2], "%.0f" % (a.particles / K), "%.0f" % grid[2],
                     "%.3f" % (dec["compute"] * 1e3), "%.3f" % (comm * 1e3), "%.3f" % (dec["sort"] * 1e3),
                     "%.3f" % (s1["gather"] * 1e3), "%.1f" % (t1 / T1), "%.0f %%" % (100 * t1 / (K * T1)),
                     "%.1f" % (t1 / T2), "%.0f %%" % (100 * t1 / (K * T2))])
    if a.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
        print("  ".join(h.rjust(w[i]) for i, h in enumerate(head)))
        for r in rows:
            print("  ".join(c.rjust(w[i]) for i, c in enumerate(r)))
    for name in ("today", "reduced"):
        if name in limits:
            print("%s: parallel efficiency falls below 50 %% at K = %d" % (name, limits[name]))
        else:
            print("%s: parallel efficiency stays at or above 50 %% up to K = %d" % (name, ks[-1]))


if __name__ == "__main__":
    main()
