#!/usr/bin/env python3
"""Short wall check for the anchor inputs (bench/lammps/anchor.in,
bench/liggghts/anchor.in): a handful of spheres resting on the split floor.

Writes a data file + .params in the format of `shearzone bench --write-lammps`
(the values computed as shearzone computes them for bench/anchor-hard.toml or
anchor-soft.toml), runs each peer for a few thousand steps and checks

  - a sphere whose centre is inside R_s is dragged round: it ends rolling
    without slip on the turning floor, v_theta -> (2/7) omega r (a free sphere
    on a moving plane);
  - a sphere whose centre is outside R_s (annulus, next to the outer wall)
    stays at rest;
  - each sphere sits at the Hertz overlap of ONE floor contact with SPEC's
    wall E* (two contacts would lift it by 37 % of that overlap);

including spheres 0.3 mm and 0.05 mm either side of the split line.

  python3 bench/lammps/wall_check.py [--workload hard|soft] [--steps N] [--peers lammps,liggghts] [--work DIR]

Exit status 1 if a check fails. Takes a few seconds per peer.
"""
import argparse
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

NU = 0.4
RHO = 1017.0
A_N = 4.1e-6
SPECIES = {"A": dict(d=2.5e-3, E=50e3, mu=0.005), "B": dict(d=3.0e-3, E=5e6, mu=0.2)}
WALL_MU = 0.2
RO, RS, OMEGA, G = 0.075, 0.0476, 0.52, 9.81


def estar(Ei, Ej):
    return 1.0 / ((1 - NU * NU) / Ei + (1 - NU * NU) / Ej)


def gstar(Ei, Ej):
    Gi, Gj = Ei / (2 * (1 + NU)), Ej / (2 * (1 + NU))
    return 1.0 / ((2 - NU) / Gi + (2 - NU) / Gj)


def hmean(a, b):
    return 2.0 / (1.0 / a + 1.0 / b)


def mass(d):
    return RHO * math.pi / 6 * d ** 3


def write_params(path, workload):
    dt = 1e-5 if workload == "hard" else 2e-5
    dmax = max(s["d"] * 1.08 for s in SPECIES.values())
    A, B = SPECIES["A"], SPECIES["B"]
    mA, mB = mass(A["d"]), mass(B["d"])
    pairs = {"AA": (A, A), "BB": (B, B), "AB": (A, B)}
    v = dict(dt=dt, skin=0.1 * dmax, omega=OMEGA, Ro=RO, Rs=RS, Rin=0.0, gravity=G, nu=NU)
    es = {k: estar(p[0]["E"], p[1]["E"]) for k, p in pairs.items()}
    es_w = {"A": estar(A["E"], A["E"]), "B": estar(B["E"], B["E"])}
    for k in pairs:
        v["E_" + k] = 2 * (1 - NU * NU) * es[k]
    for s in "AB":
        v["E_w" + s] = 2 * (1 - NU) * es_w[s]
    for k, p in pairs.items():
        v["kt_" + k] = 8 * gstar(p[0]["E"], p[1]["E"])
    for s in "AB":
        v["kt_w" + s] = 8 * gstar(SPECIES[s]["E"], SPECIES[s]["E"])
    for k, p in pairs.items():
        v["mu_" + k] = hmean(p[0]["mu"], p[1]["mu"])
    for s in "AB":
        v["mu_w" + s] = hmean(SPECIES[s]["mu"], WALL_MU)
    v["eta_AA"] = 2 * A_N * es["AA"] / (mA / 2)
    v["eta_BB"] = 2 * A_N * es["BB"] / (mB / 2)
    v["eta_AB"] = 2 * A_N * es["AB"] / (mA * mB / (mA + mB))
    v["eta_wA"] = 2 * A_N * es_w["A"] / mA
    v["eta_wB"] = 2 * A_N * es_w["B"] / mB
    v.update(E_A=A["E"], E_B=B["E"], mu_A=A["mu"], mu_B=B["mu"], A_n=A_N, m_A=mA, m_B=mB,
             Estar_wA=es_w["A"], Estar_wB=es_w["B"])
    with open(path, "w") as f:
        f.write("# wall_check.py: the values shearzone writes for bench/anchor-%s.toml\n" % workload)
        for k, x in v.items():
            f.write("variable %s equal %.17g\n" % (k, x))
    return v


def test_spheres(workload):
    """(label, r, theta_deg, expect_dragged). Centres at the one-contact
    equilibrium height."""
    s = "B" if workload == "hard" else "A"
    R = SPECIES[s]["d"] / 2
    # on a vertex of LIGGGHTS' floor meshes (floor_meshes.py defaults: rings
    # ~4 mm apart, vertex 0 of each ring at angle 0): shared by 8 and 9 triangles
    v_in = RS / round(RS / 0.004)
    v_out = RS + (RO + 0.001 - RS) / round((RO + 0.001 - RS) / 0.004)
    return s, R, [
        ("inner r=20mm", 0.020, 0.0, True),
        ("inner on a mesh vertex", v_in, 0.0, True),
        ("outer on a mesh vertex", v_out, 0.0, False),
        ("inner r=Rs-0.3mm", RS - 0.3e-3, 180.0, True),
        ("inner r=Rs-0.05mm", RS - 0.05e-3, 135.0, True),
        ("inner r=Rs-0.005mm", RS - 0.005e-3, 160.0, True),
        ("outer r=Rs+0.005mm", RS + 0.005e-3, 315.0, False),
        ("outer r=Rs+0.05mm", RS + 0.05e-3, 45.0, False),
        ("outer r=Rs+0.3mm", RS + 0.3e-3, 270.0, False),
        ("outer r=60mm", 0.060, 90.0, False),
        ("outer r=Ro-R (touches wall)", RO - R, 225.0, False),
    ]


def hertz_overlap(m, R, Es):
    return (m * G / (4.0 / 3.0 * Es * math.sqrt(R))) ** (2.0 / 3.0)


def write_data(path, workload):
    s, R, spheres = test_spheres(workload)
    m = mass(2 * R)
    Es = estar(SPECIES[s]["E"], SPECIES[s]["E"])
    delta = hertz_overlap(m, R, Es)
    t = 1 if s == "A" else 4
    with open(path, "w") as f:
        f.write("LAMMPS data file from wall_check.py (%s)\n\n%d atoms\n6 atom types\n\n" % (workload, len(spheres)))
        f.write("%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n-0.002 0.1 zlo zhi\n\nAtoms # sphere\n\n"
                % (-1.02 * RO, 1.02 * RO, -1.02 * RO, 1.02 * RO))
        for i, (_, r, th, _) in enumerate(spheres):
            a = math.radians(th)
            f.write("%d %d %.17g %.17g %.17g %.17g %.17g 0 0 0\n"
                    % (i + 1, t, 2 * R, RHO, r * math.cos(a), r * math.sin(a), R - delta))
        f.write("\nVelocities\n\n")
        for i in range(len(spheres)):
            f.write("%d 0 0 0 0 0 0\n" % (i + 1))
    return delta


def read_dump(path):
    rows = {}
    with open(path) as f:
        lines = f.read().splitlines()
    k = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS")))
    cols = lines[k].split()[2:]
    for l in lines[k + 1:]:
        if not l.strip():
            continue
        d = dict(zip(cols, map(float, l.split())))
        rows[int(d["id"])] = d
    return rows


def run(cmd, cwd, log):
    with open(log, "w") as f:
        p = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        sys.stderr.write(open(log).read()[-3000:])
        raise SystemExit("wall_check: %s failed (log %s)" % (" ".join(cmd), log))


def run_lammps(work, data, steps):
    wrap = os.path.join(work, "lmp_check.in")
    with open(wrap, "w") as f:
        f.write("include %s\n" % os.path.join(HERE, "anchor.in"))
        f.write("write_dump all custom %s id x y z vx vy vz omegax omegay omegaz modify format float %%.12g\n"
                % os.path.join(work, "lmp.dump"))
    run(["lmp", "-nocite", "-log", os.path.join(work, "lmp.log"), "-var", "data", data,
         "-var", "nsteps", str(steps), "-var", "thermo_every", str(steps), "-in", wrap],
        work, os.path.join(work, "lmp.out"))
    return read_dump(os.path.join(work, "lmp.dump"))


def run_liggghts(work, data, steps):
    lig = os.path.join(ROOT, "bench", "liggghts")
    out = os.path.join(work, "lig")
    run([sys.executable, os.path.join(lig, "prepare.py"), data, out], work, os.path.join(work, "lig_prepare.out"))
    wrap = os.path.join(work, "lig_check.in")
    with open(wrap, "w") as f:
        f.write("include %s\n" % os.path.join(lig, "anchor.in"))
        f.write('write_dump all custom %s id x y z vx vy vz omegax omegay omegaz modify format "%%d%s"\n'
                % (os.path.join(work, "lig.dump"), " %.12g" * 9))
    run(["liggghts", "-log", os.path.join(work, "lig.log"), "-var", "dir", out,
         "-var", "nsteps", str(steps), "-var", "thermo_every", str(steps), "-in", wrap],
        work, os.path.join(work, "lig.out"))
    return read_dump(os.path.join(work, "lig.dump"))


def check(name, rows, workload, delta, steps):
    s, R, spheres = test_spheres(workload)
    ok = True
    print("%s (%s, %d steps): v_theta expected (2/7) omega r on the disk, 0 on the annulus; "
          "lift = z - (R - delta_1), delta_1 = %.4g m (one contact)" % (name, workload, steps, delta))
    print("  %-28s %12s %12s %8s %10s" % ("sphere", "v_theta m/s", "expected", "ratio", "lift/delta"))
    for i, (label, r, th, dragged) in enumerate(spheres):
        d = rows[i + 1]
        rr = math.hypot(d["x"], d["y"])
        vth = (-d["y"] * d["vx"] + d["x"] * d["vy"]) / rr
        exp = 2.0 / 7.0 * OMEGA * rr if dragged else 0.0
        lift = (d["z"] - (R - delta)) / delta
        ratio = vth / exp if exp else float("nan")
        # LIGGGHTS' floor is two meshes: within ~sqrt(2 R delta) of the split
        # line a sphere also touches the rim edge of the other mesh (see
        # bench/liggghts/README.md); reported, not checked there.
        band = name == "liggghts" and abs(r - RS) < 1.1 * math.sqrt(2 * R * delta)
        bad = (dragged and not (0.8 < ratio < 1.2)) or \
              (not dragged and abs(vth) > 0.02 * 2.0 / 7.0 * OMEGA * RS) or abs(lift) > 0.2
        note = "  (edge band of the two meshes: not checked)" if band else ("  <- FAILS" if bad else "")
        print("  %-28s %12.4e %12.4e %8.3f %10.3f%s" % (label, vth, exp, ratio, lift, note))
        if bad and not band:
            ok = False
    print("  -> %s" % ("ok" if ok else "FAILED"))
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--workload", default="hard", choices=["hard", "soft"])
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--peers", default="lammps,liggghts")
    ap.add_argument("--work", default="/tmp/wall_check")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    data = os.path.join(a.work, "check_%s.data" % a.workload)
    write_params(data + ".params", a.workload)
    delta = write_data(data, a.workload)
    ok = True
    for p in a.peers.split(","):
        rows = run_lammps(a.work, data, a.steps) if p == "lammps" else run_liggghts(a.work, data, a.steps)
        ok = check(p, rows, a.workload, delta, a.steps) and ok
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
