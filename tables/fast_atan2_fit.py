#!/usr/bin/env python3
"""Fits the polynomial of tables/fast_atan2.hpp (run with /usr/bin/python3; needs mpmath and numpy).

atan(t) = t + t s P(s), s = t^2, on |t| <= tan(pi/8) (widened by 2e-4): a least-squares fit at 40 digits on
Chebyshev nodes in s (near-minimax), rounded to double. Prints the coefficients and the maximum error of the
rounded polynomial evaluated in double (Horner), against mpmath's atan."""
import sys

import mpmath as mp
import numpy as np

mp.mp.dps = 40
BOUND = mp.tan(mp.pi / 8) * mp.mpf("1.0002")


def fit(n, m=300):
    rows, rhs = [], []
    for k in range(m):
        s = (1 - mp.cos(mp.pi * (k + 0.5) / m)) / 2 * BOUND**2
        t = mp.sqrt(s)
        rows.append([t * s**j for j in range(1, n + 1)])
        rhs.append(mp.atan(t) - t)
    c, _ = mp.qr_solve(mp.matrix(rows), mp.matrix(rhs))
    return [float(c[j]) for j in range(n)]


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 9
    c = fit(n)
    t = np.linspace(-float(BOUND), float(BOUND), 40001)
    s = t * t
    p = np.zeros_like(s)
    for x in c[::-1]:
        p = p * s + x
    r = t + t * s * p
    err = max(abs(float(r[k]) - float(mp.atan(mp.mpf(float(t[k]))))) for k in range(len(t)))
    for x in c:
        print(repr(x))
    print(f"max |error| {err:.3g} rad over {len(t)} points")


if __name__ == "__main__":
    main()
