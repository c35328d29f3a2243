"""The decorators that let a core function be both the reference and the engine's code.

A function marked `@jitable` or `@jitable_arrays` is a plain Python function when the
reference core calls it, and is compiled wherever the batch engine's compiled loop calls it.
`@jitable_arrays` marks functions that take arrays, and scalar functions that must disappear
into a loop for it to be vectorised (a robot's drive, cos/sin): numba inlines them at its IR
level, so that passing arrays costs no reference counting in the engine's inner loop and LLVM
sees whole loop bodies. Small scalar functions (`@jitable`) are left to LLVM, which inlines
them on its own.
"""

from numba.extending import register_jitable

jitable = register_jitable


def jitable_arrays(fn):
    """Register fn like `jitable`, inlined wherever compiled code calls it.

    A fresh `register_jitable(inline="always")` per function: numba's decorator pops
    `inline` from the keyword arguments it closes over, so one decorator object shared by
    several functions inlines only the first of them.
    """
    return register_jitable(inline="always")(fn)
