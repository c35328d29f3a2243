"""The decorators that let a core function be both the reference and the engine's code.

A function marked `@jitable` or `@jitable_arrays` is a plain Python function when the
reference core calls it, and is compiled wherever the batch engine's compiled loop calls it.
`@jitable_arrays` marks functions that take arrays, and scalar functions that must disappear
into a loop for it to be vectorised (a robot's drive, cos/sin): numba inlines them at its IR
level, so that passing arrays costs no reference counting in the engine's inner loop and LLVM
sees whole loop bodies. Small scalar functions (`@jitable`) are left to LLVM, which inlines
them on its own.
"""

import math

from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic, overload, register_jitable

jitable = register_jitable


def jitable_arrays(fn):
    """Register fn like `jitable`, inlined wherever compiled code calls it.

    A fresh `register_jitable(inline="always")` per function: numba's decorator pops
    `inline` from the keyword arguments it closes over, so one decorator object shared by
    several functions inlines only the first of them.
    """
    return register_jitable(inline="always")(fn)


def power_of_two(e):
    """Return 2^e exactly, for a whole e with -1022 <= e <= 1023 (a normal double).

    Plain Python computes it with `math.ldexp`; compiled code writes the exponent field
    instead (no table to gather from, so the loops that call it stay vector loops). Both give
    the one double that is 2^e.
    """
    return math.ldexp(1.0, e)


@intrinsic
def _double_from_bits(typingctx, bits):
    """Reinterpret an int64's bits as a float64 (compiled code only)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())
    return types.float64(types.int64), codegen


@overload(power_of_two, inline="always")
def _power_of_two_compiled(e):
    def impl(e):
        return _double_from_bits((e + 1023) << 52)
    return impl
