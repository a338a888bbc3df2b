#!/usr/bin/env python3
"""Coefficients of `ATAN` in crates/um2as-core/src/fastmath.rs (needs mpmath).

atan(x) = x + x·z·g(z), z = x², on |x| <= tan(π/8): g is fitted by Chebyshev interpolation
(mpmath.chebyfit, 40 digits) with 11 coefficients, highest degree first, and the double
Horner evaluation is checked against mpmath's atan on random points.

    python3 scripts/fit_atan.py
"""
import random

import mpmath as mp

mp.mp.dps = 40
T = mp.tan(mp.pi / 8)


def g(z):
    if z == 0:
        return mp.mpf(-1) / 3
    s = mp.sqrt(z)
    return (mp.atan(s) / s - 1) / z


poly, err = mp.chebyfit(g, [0, T * T], 11, error=True)
cs = [float(c) for c in poly]
worst = mp.mpf(0)
rng = random.Random(1)
for _ in range(20000):
    x = rng.uniform(-float(T), float(T))
    if x == 0:
        continue
    z = x * x
    acc = cs[0]
    for c in cs[1:]:
        acc = acc * z + c
    exact = mp.atan(mp.mpf(x))
    worst = max(worst, abs(mp.mpf(x + x * (z * acc)) - exact) / abs(exact))
print("fit error of g:", mp.nstr(err, 3), " worst relative error of atan in doubles:", mp.nstr(worst, 3))
for c in cs:
    print(f"    {c!r},")
