"""cos and sin of a robot's heading, bit for bit the same in the interpreted core and the engine.

The engine computes the next pose of every robot of several groups in one loop, which the
compiler turns into vector instructions only if nothing in it calls the C library. So, as for
sigma (`logistic.py`), cos and sin are written out with IEEE double additions and
multiplications:

    x = k pi/2 + r,   k = round(2 x / pi),   |r| <= pi/4,

with pi/2 in three parts (the first two of 33 significant bits, so k times each is exact for
|k| < 2^20), Taylor polynomials of sin r (to r^17) and cos r (to r^16), whose truncation errors
are below 1e-19 and 3e-18, and the quadrant k mod 4 picking sign and order. Within 2 ulp of
the exact values for |x| up to 1e5 rad (`test_core_model` checks it); a heading turns at most
about 0.35 rad per step and is drawn anew at every re-placement, so it stays far inside that.

The same holds across machines: the C library picks its sin, cos and atan2 by the processor
(glibc has FMA variants), and numpy its vector versions, whose last bits differ; one ulp in a
start pose or an IR axis sends a trial elsewhere. So every angle the model turns into a
direction, or back, goes through this module: `cos_sin` and `arctangent2` (start poses, the
foraging light, IR axes, the camera's sectors, the IR table's bearing), which use only
additions, multiplications, divisions and square roots, all correctly rounded by IEEE 754.
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext
from fractions import Fraction

from .jit import jitable, jitable_arrays

PI_DIGITS = "3.14159265358979323846264338327950288419716939937510582097494459"


def _leading_bits(value: Decimal, bits: int = 33) -> float:
    """Return value truncated to its `bits` leading significant bits, as a float."""
    mantissa, exponent = math.frexp(float(value))
    return math.ldexp(math.floor(math.ldexp(mantissa, bits)), exponent - bits)


def _half_pi_parts():
    """Return 2/pi, and pi/2 as three floats whose sum is pi/2 to about 2^-120."""
    with localcontext() as ctx:
        ctx.prec = 60
        half_pi = Decimal(PI_DIGITS) / 2
        first = _leading_bits(half_pi)
        second = _leading_bits(half_pi - Decimal(first))
        third = float(half_pi - Decimal(first) - Decimal(second))
        return float(1 / half_pi), (first, second, third)


TWO_OVER_PI, (HALF_PI_1, HALF_PI_2, HALF_PI_3) = _half_pi_parts()
S3, S5, S7, S9, S11, S13, S15, S17 = (float(Fraction((-1) ** n, math.factorial(2 * n + 1)))
                                      for n in range(1, 9))
C2, C4, C6, C8, C10, C12, C14, C16 = (float(Fraction((-1) ** n, math.factorial(2 * n)))
                                      for n in range(1, 9))


@jitable_arrays
def cos_sin(x):
    """Return (cos x, sin x)."""
    k = math.floor(x * TWO_OVER_PI + 0.5)
    r = ((x - k * HALF_PI_1) - k * HALF_PI_2) - k * HALF_PI_3
    r2 = r * r
    s = r + r * r2 * (S3 + r2 * (S5 + r2 * (S7 + r2 * (S9 + r2 * (S11 + r2 * (S13 + r2 * (
        S15 + r2 * S17)))))))
    c = 1.0 + r2 * (C2 + r2 * (C4 + r2 * (C6 + r2 * (C8 + r2 * (C10 + r2 * (C12 + r2 * (
        C14 + r2 * C16)))))))
    odd = (k & 1) == 1
    cos_x = -s if odd else c
    sin_x = c if odd else s
    if (k & 2) == 2:
        return -cos_x, -sin_x
    return cos_x, sin_x


PI = 2.0 * (HALF_PI_1 + HALF_PI_2)   # pi, correctly rounded (the two parts add exactly)
A3, A5, A7, A9, A11, A13, A15, A17 = (float(Fraction((-1) ** n, 2 * n + 1)) for n in range(1, 9))


@jitable
def arctangent(t):
    """Return atan t for |t| <= 1 (within 6 ulp).

    Three halvings, atan t = 2 atan(t / (1 + sqrt(1 + t^2))), bring |t| below tan(pi/32),
    where the Taylor series to t^17 is exact to double precision; then times 8 (exact).
    """
    for _ in range(3):
        t = t / (1.0 + math.sqrt(1.0 + t * t))
    t2 = t * t
    return 8.0 * (t + t * t2 * (A3 + t2 * (A5 + t2 * (A7 + t2 * (A9 + t2 * (A11 + t2 * (
        A13 + t2 * (A15 + t2 * A17))))))))


@jitable
def arctangent2(y, x):
    """Return the angle of (x, y) in [-pi, pi], like math.atan2 (within 6 ulp; -0.0 reads as 0)."""
    ax, ay = abs(x), abs(y)
    if ax == 0.0 and ay == 0.0:
        return 0.0
    if ay <= ax:
        angle = arctangent(ay / ax)
    else:
        angle = (HALF_PI_1 + HALF_PI_2) - arctangent(ax / ay)
    if x < 0.0:
        angle = PI - angle
    return -angle if y < 0.0 else angle


def tangent(x: float) -> float:
    """Return tan x (|x| < pi/2), from `cos_sin`."""
    c, s = cos_sin(x)
    return s / c
