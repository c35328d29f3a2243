"""Evolution (Section 6): operators, the three ask/tell algorithms, runs and studies."""

from taskalloc_ros.evolution.algorithms import (CONDITIONS, EvoAclonalMulti, EvoAclonalSingle,
                                                EvoClonal, ToldGeneration, make_algorithm)

__all__ = ["CONDITIONS", "EvoAclonalMulti", "EvoAclonalSingle", "EvoClonal", "ToldGeneration",
           "make_algorithm"]
