#!/usr/bin/env python3
"""Reference figures for docs/PERFORMANCE.md, measured on this machine in the same run as
um2as's (so that host speed cancels out of the ratios): the issue's numpy closed form and scipy
`as_euler` pipelines for markers -> joint angles, and numpy 2-camera linear triangulation.

    python3 scripts/reference.py [--frames N]

Prints `RESULT key value unit what` lines, as the cli_pipeline bench does. Needs numpy and
scipy (`pip install numpy scipy`); perf.sh skips it, and says so, without them.

The work matches um2as's thesis-model trial: 22 markers, 9 segments (each from 2 or 3
markers: primary axis, Gram-Schmidt secondary), 8 joints (relative rotation P^T D, then
z-x-y Cardan angles), every frame. The marker values are random: the arithmetic is the same
whatever they are.
"""

import argparse
import time

import numpy as np
from scipy.spatial.transform import Rotation

SEGMENTS = 9
JOINTS = 8
MARKERS = 22


def median_time(f, runs):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return sorted(times)[len(times) // 2]


def frames_of(markers):
    """Per segment: its rotation as nine element arrays m[row][col] (columns x, y, z), each
    over all frames; `markers` is [marker][xyz] of frame arrays (structure of arrays)."""
    out = []
    for s in range(SEGMENTS):
        a, b, c = (markers[(2 * s + k) % MARKERS] for k in range(3))
        p = [a[i] - b[i] for i in range(3)]
        q = [c[i] - b[i] for i in range(3)]
        inv = 1.0 / np.sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2])
        e1 = [x * inv for x in p]
        d = e1[0] * q[0] + e1[1] * q[1] + e1[2] * q[2]
        r = [q[i] - e1[i] * d for i in range(3)]
        inv = 1.0 / np.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
        e2 = [x * inv for x in r]
        e3 = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ]
        out.append([[e1[i], e2[i], e3[i]] for i in range(3)])
    return out


def element(p, d, r, c):
    """Element (r, c) of P^T D: column r of P dotted with column c of D."""
    return p[0][r] * d[0][c] + p[1][r] * d[1][c] + p[2][r] * d[2][c]


def numpy_closed_form(markers):
    rot = frames_of(markers)
    n = markers[0][0].shape[0]
    out = np.empty((JOINTS, 3, n))
    for j in range(JOINTS):
        p, d = rot[j], rot[j + 1]
        # z-x-y Cardan: phi about z, theta about x', psi about y'' (five elements needed).
        out[j, 0] = np.arctan2(-element(p, d, 0, 1), element(p, d, 1, 1))
        out[j, 1] = np.arcsin(np.clip(element(p, d, 2, 1), -1.0, 1.0))
        out[j, 2] = np.arctan2(-element(p, d, 2, 0), element(p, d, 2, 2))
    return out


def scipy_as_euler(markers):
    rot = frames_of(markers)
    n = markers[0][0].shape[0]
    out = np.empty((JOINTS, n, 3))
    for j in range(JOINTS):
        p, d = rot[j], rot[j + 1]
        b = np.empty((n, 3, 3))
        for r in range(3):
            for c in range(3):
                b[:, r, c] = element(p, d, r, c)
        out[j] = Rotation.from_matrix(b).as_euler("ZXY")
    return out


def triangulate(p1, p2, uv1, uv2):
    """Linear (DLT) least-squares triangulation of every point from two 3x4 cameras: the
    normal equations, solved by Cramer's rule over all points at once."""
    rows = []
    for p, (u, v) in ((p1, uv1), (p2, uv2)):
        rows.append([u * p[2, k] - p[0, k] for k in range(4)])
        rows.append([v * p[2, k] - p[1, k] for k in range(4)])
    ata = [[sum(r[i] * r[j] for r in rows) for j in range(3)] for i in range(3)]
    aty = [sum(-r[i] * r[3] for r in rows) for i in range(3)]

    def det(m):
        return (
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        )

    inv = 1.0 / det(ata)
    cols = []
    for k in range(3):
        m = [[aty[i] if j == k else ata[i][j] for j in range(3)] for i in range(3)]
        cols.append(det(m) * inv)
    return cols


def report(key, value, unit, what):
    print(f"{what:<52} {value:>12.3f} {unit}")
    print(f"RESULT {key} {value} {unit} {what}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=200_000)
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    rng = np.random.default_rng(6)
    n = args.frames
    markers = [[rng.normal(size=n) * 100.0 for _ in range(3)] for _ in range(MARKERS)]
    jf = n * JOINTS
    t = median_time(lambda: numpy_closed_form(markers), args.runs)
    report("numpy_angles", jf / t / 1e6, "M joint-frames/s", "numpy closed form (reference)")
    t = median_time(lambda: scipy_as_euler(markers), args.runs)
    report("scipy_angles", jf / t / 1e6, "M joint-frames/s", "scipy as_euler pipeline (reference)")
    p1 = rng.normal(size=(3, 4))
    p2 = rng.normal(size=(3, 4))
    uv1 = (rng.normal(size=n), rng.normal(size=n))
    uv2 = (rng.normal(size=n), rng.normal(size=n))
    t = median_time(lambda: triangulate(p1, p2, uv1, uv2), args.runs)
    report("numpy_triangulation", n / t / 1e6, "M marker-frames/s", "numpy 2-camera triangulation (reference)")


if __name__ == "__main__":
    main()
