"""The firing-rate function of eqs (1)-(3), sigma(x) = 1 / (1 + e^-x), bit for bit the same in
the interpreted core and in the compiled engine.

The engine evaluates sigma for every robot of several groups in one loop, which the compiler
turns into vector instructions; a call to the C library's exp would stop that (and its result
is not specified to the last bit across libraries). So the exponential is written out here,
with IEEE double additions and multiplications only, which Python's floats and the compiled
code carry out identically:

    e^x = 2^(k/64) * e^r,   k = round(64 x / ln 2),   r = x - k ln(2)/64,   |r| <= ln(2)/128,

with e^r - 1 a degree-5 Taylor polynomial (truncation error below 2^-54), ln(2)/64 split in a
high part whose product with k is exact and a low part, and 2^(j/64) from a table computed with
60-digit decimal arithmetic, so correctly rounded on every machine. The result is within 1 ulp
of the exact exponential (`test_core_model` checks it against a 100-digit reference).

Arguments of sigma are clamped to [-700, 700]: beyond +37 sigma is 1.0 to double precision
anyway, and below -700 it is under 1e-304.

`sigmoid_rows`, σ over rows of lanes, calls `sigmoid` on each element in the interpreted core;
compiled, it is `sigmoid_rows_in_passes`, the same numbers in three passes over each row, so
that the compiler can vectorise two of them on a CPU without AVX-512: k stays a float
(`np.floor`; turning a double into an integer has no vector instruction on AVX2), its integer
bits come from adding 1.5 * 2^52 (the "shifter": the sum's low bits are k, read by a bit cast),
2^(k >> 6) is built in the double's exponent field, and only the 2^(j/64) table's load runs
alone, in a pass of its own (a gather the cost model would not vectorise, and which kept the
whole loop scalar).
"""

from __future__ import annotations

import math
import struct
from decimal import Decimal, localcontext

import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic, overload

from .jit import jitable, jitable_arrays

TABLE_BITS = 6
TABLE_SIZE = 1 << TABLE_BITS
SIGMOID_CLAMP = 700.0


def _exact_tables():
    """Return 2^(j/64) for j < 64, the split ln(2)/64 and 64/ln(2), from 60-digit decimals."""
    with localcontext() as ctx:
        ctx.prec = 60
        fractions = np.array([float(Decimal(2) ** (Decimal(j) / TABLE_SIZE))
                              for j in range(TABLE_SIZE)])
        step = Decimal(2).ln() / TABLE_SIZE
        step_hi = math.ldexp(math.floor(math.ldexp(float(step), 39)), -39)  # 33 significant bits
        return (fractions, float(1 / step), step_hi, float(step - Decimal(step_hi)),
                float(Decimal(10).ln()))


POW2_FRACTIONS, INV_STEP, STEP_HI, STEP_LO, LN10 = _exact_tables()
# 2^e for every e that e^x needs on the clamped domain (k >> 6 spans about +-1010).
POW2_MIN_EXPONENT = -1012
POW2 = np.array([math.ldexp(1.0, e) for e in range(POW2_MIN_EXPONENT, 1012)])


@jitable_arrays
def reduced_exponential_minus_1(x, k):
    """Return e^r - 1 for r = x - k ln(2)/64, k = round(64 x / ln 2) (an int or a whole float)."""
    r = (x - k * STEP_HI) - k * STEP_LO
    return r * (1.0 + r * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0)))))


@jitable
def exponential(x):
    """Return e^x for |x| <= 700 (within 1 ulp), from table, polynomial and exact scaling."""
    k = math.floor(x * INV_STEP + 0.5)
    scale = POW2_FRACTIONS[k & (TABLE_SIZE - 1)]
    return ((scale + scale * reduced_exponential_minus_1(x, k))
            * POW2[(k >> TABLE_BITS) - POW2_MIN_EXPONENT])


def power_of_ten(x: float) -> float:
    """Return 10^x for |x| <= 300, as e^(x ln 10) (within 6 ulp; the decay constants tau)."""
    return exponential(float(x) * LN10)


@jitable
def sigmoid(x):
    """Return the firing rate sigma(x) = 1 / (1 + e^-x)."""
    x = min(max(x, -SIGMOID_CLAMP), SIGMOID_CLAMP)
    return 1.0 / (1.0 + exponential(-x))


def float_bits(x) -> int:
    """Return the IEEE bits of the double x as a signed 64-bit integer (a bit cast)."""
    return struct.unpack("<q", struct.pack("<d", x))[0]


def bits_float(bits) -> float:
    """Return the double whose IEEE bits are the signed 64-bit integer bits (a bit cast)."""
    return struct.unpack("<d", struct.pack("<q", bits))[0]


@intrinsic
def _bitcast_to_int(typingctx, x):
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))
    return types.int64(types.float64), codegen


@intrinsic
def _bitcast_to_float(typingctx, bits):
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())
    return types.float64(types.int64), codegen


@overload(float_bits, inline="always")
def _float_bits_compiled(x):
    return lambda x: _bitcast_to_int(x)


@overload(bits_float, inline="always")
def _bits_float_compiled(bits):
    return lambda bits: _bitcast_to_float(bits)


# k + SHIFT_K (>= 0 on the clamped domain, a multiple of the table's size) in the low bits of
# k + SHIFTER, whose bits are SHIFTER_BITS + k + SHIFT_K (|k| < 2^51: the sum is exact).
SHIFT_K = -POW2_MIN_EXPONENT * TABLE_SIZE
SHIFTER_BITS = float_bits(1.5 * 2.0 ** 52)
SHIFTER = 1.5 * 2.0 ** 52 + SHIFT_K
EXPONENT_BIAS = 1023


def sigmoid_rows(block, first, last, work, work_row):
    """Replace rows first..last-1 of a 2-D array by their sigmoids.

    The interpreted core calls `sigmoid` on each element; compiled code runs
    `sigmoid_rows_in_passes` instead (the same bits, in vector instructions), which uses two
    rows of `work` from `work_row` on.
    """
    for row in range(first, last):
        for lane in range(block.shape[1]):
            block[row, lane] = sigmoid(block[row, lane])


def sigmoid_rows_in_passes(block, first, last, work, work_row):
    """`sigmoid_rows` in three passes over each row (see the module's docstring).

    The same bits as `sigmoid` on every element: e^r - 1 and k, then the table's 2^(j/64), then
    the product and σ. work[work_row] holds k, work[work_row + 1] the table's values.
    """
    lanes = block.shape[1]
    for row in range(first, last):
        for lane in range(lanes):
            x = -min(max(block[row, lane], -SIGMOID_CLAMP), SIGMOID_CLAMP)
            k = np.floor(x * INV_STEP + 0.5)
            block[row, lane] = reduced_exponential_minus_1(x, k)
            work[work_row, lane] = k
        for lane in range(lanes):
            work[work_row + 1, lane] = POW2_FRACTIONS[int(work[work_row, lane]) & (TABLE_SIZE - 1)]
        for lane in range(lanes):
            shifted = float_bits(work[work_row, lane] + SHIFTER) - SHIFTER_BITS  # k + SHIFT_K
            power = bits_float(((shifted >> TABLE_BITS) + POW2_MIN_EXPONENT + EXPONENT_BIAS)
                               << 52)                                           # 2^(k >> 6)
            scale = work[work_row + 1, lane]
            block[row, lane] = 1.0 / (1.0 + (scale + scale * block[row, lane]) * power)


@overload(sigmoid_rows, inline="always")
def _sigmoid_rows_compiled(block, first, last, work, work_row):
    return sigmoid_rows_in_passes
