#!/usr/bin/env python3
"""Fits the polynomials of src/fast_math.hpp (Debian: python3-mpmath). Prints each fit's error bound on the
final log1p or atan value (relative), and the coefficients in ascending powers, rounded to double.

  P(w) = (atan(sqrt w) / sqrt w - 1) / w          on [0, tan^2(pi/8)]:       atan(z) = z + z w P(z^2)
  Q(w) = (2 atanh(sqrt w) - 2 sqrt w) / w^(3/2)   on [0, (3 - 2 sqrt 2)^2]:  log(m) = 2 s + s w Q(s^2)
"""
import mpmath as mp

mp.mp.dps = 50


def atan_p(w):
    if w == 0:
        return mp.mpf(-1) / 3
    z = mp.sqrt(w)
    return (mp.atan(z) / z - 1) / w


def log_q(w):
    if w == 0:
        return mp.mpf(2) / 3
    s = mp.sqrt(w)
    return (2 * mp.atanh(s) - 2 * s) / (s * w)


fits = [
    ("atan P", atan_p, mp.tan(mp.pi / 8) ** 2, 10),
    ("log Q", log_q, ((mp.sqrt(2) - 1) / (mp.sqrt(2) + 1)) ** 2, 6),
]
for name, f, top, degree in fits:
    coefficients, error = mp.chebyfit(f, [0, top], degree + 1, error=True)
    # The polynomial's error reaches the result multiplied by w (atan) or w / 2 (log): at most top times it.
    print(f"{name}, degree {degree}: error on the result below {mp.nstr(error * top, 3)}")
    print("  " + ", ".join(repr(float(c)) for c in reversed(coefficients)))
