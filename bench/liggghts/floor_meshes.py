#!/usr/bin/env python3
"""Triangle meshes (ASCII STL) of the split-bottom floor for bench/liggghts/anchor.in.

  floor_inner.stl  the disk r < R_s at z = 0 (turned by fix mesh/surface
                   surface_ang_vel, so the mesh itself does not move)
  floor_outer.stl  the annulus R_s < r < R_out at z = 0 (still); R_out lies
                   just outside the outer cylinder R_o (the polygon's inscribed
                   circle is larger than R_o), so no particle sees its rim

Both are built from concentric rings about ~h apart, neighbouring rings joined
by a zipper triangulation. The two meshes share the split ring: n_split
vertices on the circle R_s (a polygon whose chords lie at most
R_s (1 - cos(pi / n_split)) inside the circle: 3.6 um for 256 at 47.6 mm).
The disk has no vertex at the centre: LIGGGHTS' surface_ang_vel refuses a
node whose surface speed is below 1e-5 m/s, so the innermost ring (6
vertices) is closed by a fan from one of its vertices.

  python3 bench/liggghts/floor_meshes.py --Ro 0.075 --Rs 0.0476 --out DIR
"""
import argparse
import math
import os


def ring(r, n, phase=0.0):
    return [(r * math.cos(phase + 2 * math.pi * k / n), r * math.sin(phase + 2 * math.pi * k / n)) for k in range(n)]


def zipper(a, b):
    """Triangles between ring a (inner) and ring b (outer), both starting at
    angle ~0 and running counter-clockwise; normals +z."""
    na, nb = len(a), len(b)
    tris = []
    i = j = 0
    while i < na or j < nb:
        # advance on the ring whose next vertex comes first in angle
        ta = (i + 1) / na
        tb = (j + 1) / nb
        if j >= nb or (i < na and ta <= tb):
            tris.append((a[i % na], b[j % nb], a[(i + 1) % na]))
            i += 1
        else:
            tris.append((a[i % na], b[j % nb], b[(j + 1) % nb]))
            j += 1
    return tris


def ring_counts(radii, h, fixed):
    return [fixed.get(k, max(6, int(round(2 * math.pi * r / h)))) for k, r in enumerate(radii)]


def disk(Rs, h, n_split):
    K = max(1, int(round(Rs / h)))
    radii = [Rs * (k + 1) / K for k in range(K)]
    counts = ring_counts(radii, h, {0: 6, K - 1: n_split})
    rings = [ring(r, n) for r, n in zip(radii, counts)]
    tris = []
    c = rings[0]
    for k in range(1, len(c) - 1):  # fan from vertex 0: no node at the centre
        tris.append((c[0], c[k], c[k + 1]))
    for a, b in zip(rings, rings[1:]):
        tris += zipper(a, b)
    return tris


def annulus(Rs, Rout, h, n_split):
    K = max(1, int(round((Rout - Rs) / h)))
    radii = [Rs + (Rout - Rs) * k / K for k in range(K + 1)]
    counts = ring_counts(radii, h, {0: n_split})
    rings = [ring(r, n) for r, n in zip(radii, counts)]
    tris = []
    for a, b in zip(rings, rings[1:]):
        tris += zipper(a, b)
    return tris, counts[-1]


def area(tris):
    s = 0.0
    for (ax, ay), (bx, by), (cx, cy) in tris:
        s += 0.5 * ((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))
    return s


def write_stl(path, name, tris):
    with open(path, "w") as f:
        f.write("solid %s\n" % name)
        for t in tris:
            f.write("  facet normal 0 0 1\n    outer loop\n")
            for x, y in t:
                f.write("      vertex %.12e %.12e 0\n" % (x, y))
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid %s\n" % name)


def make(Ro, Rs, out, h=0.004, n_split=256, margin=0.001):
    """Writes out/floor_inner.stl and out/floor_outer.stl; returns a summary."""
    if not 0 < Rs < Ro:
        raise ValueError("need 0 < R_s < R_o (got R_s = %g, R_o = %g)" % (Rs, Ro))
    Rout = Ro + margin
    d = disk(Rs, h, n_split)
    a, n_out = annulus(Rs, Rout, h, n_split)
    if Rout * math.cos(math.pi / n_out) <= Ro:
        raise ValueError("annulus polygon does not cover R_o; lower h")
    os.makedirs(out, exist_ok=True)
    write_stl(os.path.join(out, "floor_inner.stl"), "floor_inner", d)
    write_stl(os.path.join(out, "floor_outer.stl"), "floor_outer", a)
    for name, tris in (("disk", d), ("annulus", a)):
        if min(area([t]) for t in tris) <= 0:
            raise ValueError("%s mesh has a degenerate or flipped triangle" % name)
    return ("floor meshes: disk %d triangles (area %.6g m^2, circle %.6g), annulus %d triangles, "
            "split polygon %d vertices (max chord sag %.2g m), outer polygon radius %.4g m"
            % (len(d), area(d), math.pi * Rs * Rs, len(a), n_split, Rs * (1 - math.cos(math.pi / n_split)), Rout))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--Ro", type=float, required=True, help="outer cylinder radius [m]")
    ap.add_argument("--Rs", type=float, required=True, help="split radius [m]")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--h", type=float, default=0.004, help="target ring spacing / edge length [m]")
    ap.add_argument("--n-split", type=int, default=256, help="vertices on the split circle")
    a = ap.parse_args()
    print(make(a.Ro, a.Rs, a.out, a.h, a.n_split))


if __name__ == "__main__":
    main()
