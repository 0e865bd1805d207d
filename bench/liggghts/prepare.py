#!/usr/bin/env python3
"""Turns a shearzone LAMMPS data file (+ FILE.params, from
`shearzone bench CONFIG --write-lammps FILE`) into the inputs of
bench/liggghts/anchor.in:

  OUT/anchor.data     the same atoms, 8 atom types (7, 8: the walls met by
                      species A, B), "Atoms" section without the style comment
  OUT/anchor.params   the .params variables (LIGGGHTS reads the same syntax)
  OUT/materials.in    fix property/global: E, nu per type; e, mu per type pair
  OUT/floor_inner.stl, OUT/floor_outer.stl   the split floor (floor_meshes.py)

Materials. LIGGGHTS forms E* = ((1-nu_i^2)/E_i + (1-nu_j^2)/E_j)^-1 and
G* = (2(2-nu_i)(1+nu_i)/E_i + ...)^-1 from per-type E and nu: SPEC §1's
formulas, so the particle types get their species' E and the wall types the E
that reproduces shearzone's wall E* (= the particle's own E for the anchors).
Friction is given per type pair (SPEC's harmonic means, mu_wA / mu_wB for the
walls). LIGGGHTS' Hertz model damps with a coefficient of restitution e
(gamma ~ sqrt(m* k_n), the Tsuji form) instead of SPEC's Brilliantov term;
e is set per pair to what SPEC's A_n gives at impact speed |omega| R_s
(shearzone's default restitution speed), by the Mueller-Poeschel Pade
(SPEC §8a), for mean-size particles.

  python3 bench/liggghts/prepare.py DATA OUT
"""
import math
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import floor_meshes  # noqa: E402


def read_params(path):
    v = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*variable\s+(\S+)\s+equal\s+(\S+)", line)
            if m:
                v[m.group(1)] = float(m.group(2))
    return v


def pade_restitution(A_n, E_star, R_star, m_eff, v):
    rho = 4.0 / 3.0 * E_star * math.sqrt(R_star)
    beta = 1.5 * A_n * (rho / m_eff) ** 0.4
    s = math.sqrt(beta) * v ** 0.1
    num = 1 + 1.07232 * s + 0.574198 * s ** 2 + 0.141552 * s ** 3
    den = (1 + 1.07232 * s + 1.72765 * s ** 2 + 1.37842 * s ** 3 + 1.19449 * s ** 4 + 0.467273 * s ** 5
           + 0.235585 * s ** 6)
    return num / den


def convert_data(src, dst):
    """Copies the data file with 8 atom types; returns per-type counts, mean
    diameters and the density."""
    counts, dsum, rho = {}, {}, None
    section = None
    with open(src) as f, open(dst, "w") as g:
        for line in f:
            s = line.strip()
            if re.match(r"^\d+\s+atom types$", s):
                if int(s.split()[0]) != 6:
                    raise SystemExit("prepare.py: expected 6 atom types in %s, got: %s" % (src, s))
                g.write("8 atom types\n")
                continue
            if s.startswith("Atoms"):
                section = "atoms"
                g.write("Atoms\n")
                continue
            if s in ("Velocities", "Masses"):
                section = s
            if section == "atoms" and s and s[0].isdigit():
                c = s.split()
                t, d = int(c[1]), float(c[2])
                counts[t] = counts.get(t, 0) + 1
                dsum[t] = dsum.get(t, 0.0) + d
                rho = float(c[3]) if rho is None else rho
            g.write(line)
    return counts, dsum, rho or 1017.0


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    data, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    p = read_params(data + ".params")
    need = ["dt", "skin", "omega", "Ro", "Rs", "Rin", "gravity", "nu", "E_A", "E_B", "mu_AA", "mu_BB", "mu_AB",
            "mu_wA", "mu_wB", "A_n", "m_A", "m_B", "Estar_wA", "Estar_wB"]
    missing = [k for k in need if k not in p]
    if missing:
        raise SystemExit("prepare.py: %s.params lacks %s (written by an older shearzone?)" % (data, ", ".join(missing)))
    counts, dsum, rho = convert_data(data, os.path.join(out, "anchor.data"))
    with open(data + ".params") as f, open(os.path.join(out, "anchor.params"), "w") as g:
        g.write("# copied by bench/liggghts/prepare.py from %s.params\n" % os.path.basename(data))
        for line in f:
            if line.lstrip().startswith("variable"):
                g.write(line)

    nu = p["nu"]
    # mean diameters from the mean masses (the density of the data file)
    dA = (6 * p["m_A"] / (math.pi * rho)) ** (1 / 3.0)
    dB = (6 * p["m_B"] / (math.pi * rho)) ** (1 / 3.0)
    RA, RB = dA / 2, dB / 2
    mA, mB = p["m_A"], p["m_B"]

    def estar(Ei, Ej):
        return 1.0 / ((1 - nu * nu) / Ei + (1 - nu * nu) / Ej)

    def wall_E(E_p, Es_w):
        inv = 1.0 / Es_w - (1 - nu * nu) / E_p
        if inv <= 0:
            raise SystemExit("prepare.py: wall E* %g is not reachable with a finite wall modulus" % Es_w)
        return (1 - nu * nu) / inv

    EwA, EwB = wall_E(p["E_A"], p["Estar_wA"]), wall_E(p["E_B"], p["Estar_wB"])
    E = [p["E_A"]] * 3 + [p["E_B"]] * 3 + [EwA, EwB]
    v = abs(p["omega"]) * p["Rs"]
    eAA = pade_restitution(p["A_n"], estar(p["E_A"], p["E_A"]), RA / 2, mA / 2, v)
    eBB = pade_restitution(p["A_n"], estar(p["E_B"], p["E_B"]), RB / 2, mB / 2, v)
    eAB = pade_restitution(p["A_n"], estar(p["E_A"], p["E_B"]), RA * RB / (RA + RB), mA * mB / (mA + mB), v)
    ewA = pade_restitution(p["A_n"], p["Estar_wA"], RA, mA, v)
    ewB = pade_restitution(p["A_n"], p["Estar_wB"], RB, mB, v)
    sp = [0, 0, 0, 1, 1, 1, 2, 3]  # 0 A, 1 B, 2 wall of A, 3 wall of B
    e_tab = {(0, 0): eAA, (1, 1): eBB, (0, 1): eAB, (0, 2): ewA, (1, 3): ewB,
             (0, 3): ewA, (1, 2): ewB, (2, 2): 0.5, (3, 3): 0.5, (2, 3): 0.5}
    mu_tab = {(0, 0): p["mu_AA"], (1, 1): p["mu_BB"], (0, 1): p["mu_AB"], (0, 2): p["mu_wA"], (1, 3): p["mu_wB"],
              (0, 3): p["mu_wA"], (1, 2): p["mu_wB"], (2, 2): 0.0, (3, 3): 0.0, (2, 3): 0.0}

    def matrix(tab):
        rows = []
        for i in range(8):
            rows.append(" ".join("%.12g" % tab[tuple(sorted((sp[i], sp[j])))] for j in range(8)))
        return " &\n    ".join(rows)

    with open(os.path.join(out, "materials.in"), "w") as g:
        g.write("# written by bench/liggghts/prepare.py from %s (types 1-3 A, 4-6 B, 7 wall of A, 8 wall of B)\n"
                % os.path.basename(data))
        g.write("# restitution at |omega| R_s = %.4g m/s from SPEC's A_n = %g s: A-A %.4f, B-B %.4f, A-B %.4f, "
                "wall-A %.4f, wall-B %.4f\n" % (v, p["A_n"], eAA, eBB, eAB, ewA, ewB))
        g.write("fix m1 all property/global youngsModulus peratomtype %s\n" % " ".join("%.12g" % x for x in E))
        g.write("fix m2 all property/global poissonsRatio peratomtype %s\n" % " ".join(["%.12g" % nu] * 8))
        g.write("fix m3 all property/global coefficientRestitution peratomtypepair 8 &\n    %s\n" % matrix(e_tab))
        g.write("fix m4 all property/global coefficientFriction peratomtypepair 8 &\n    %s\n" % matrix(mu_tab))
    nA = counts.get(1, 0) + counts.get(2, 0) + counts.get(3, 0)
    nB = counts.get(4, 0) + counts.get(5, 0) + counts.get(6, 0)
    walltype = 7 if nA >= nB else 8
    with open(os.path.join(out, "anchor.params"), "a") as g:
        g.write("# LIGGGHTS allows one mesh wall fix: every particle meets walls of this type\n")
        g.write("variable walltype equal %d\n" % walltype)
    if nA > 0 and nB > 0:
        sys.stderr.write("prepare.py: note: a mixture; LIGGGHTS takes one mesh wall fix, so both species meet "
                         "walls of %s's material (type %d): the other species' wall E* is not shearzone's\n"
                         % ("A" if walltype == 7 else "B", walltype))
    summary = floor_meshes.make(p["Ro"], p["Rs"], out)
    n = sum(counts.values())
    print("prepare.py: %d atoms (per type %s) -> %s; restitution A-A %.4f B-B %.4f A-B %.4f wall-A %.4f wall-B %.4f; %s"
          % (n, dict(sorted(counts.items())), out, eAA, eBB, eAB, ewA, ewB, summary))


if __name__ == "__main__":
    main()
