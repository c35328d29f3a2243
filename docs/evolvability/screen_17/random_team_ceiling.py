"""How often a team drawn at random is allocated right, when no robot's choice depends on another's.

    python docs/evolvability/screen_17/random_team_ceiling.py [--robots 5] [--step 0.01]

Under trial.allocation_rule majority_with_minority (the default), Phase 2 is right in Env A
when every robot does a task, a majority forages and at least one patrols (in B the reverse).
Two populations, every robot doing a task:

- independent deciders: each robot forages with probability a in Env A and b in Env B,
  patrols otherwise, whatever its teammates do;
- fixed roles drawn at random: a population of readers (forage in A, patrol in B), foragers
  and patrollers in proportions (r, f, p), each team R robots drawn from it independently
  (Section 6.2's recomposition with no selection among teams).

For each, the best share of trials allocated right, over a grid of its parameters, is
printed with the parameters that give it.
"""

import argparse
import itertools
from math import comb

from taskalloc_ros.core.fitness import allocation_correct
from taskalloc_ros.core.params import ENV_A, ENV_B, RULE_WITH_MINORITY


def right(n_f: int, robots: int, environment: int) -> bool:
    """Whether n_f foragers and the rest patrolling is a right allocation (the default rule)."""
    return bool(allocation_correct(n_f, robots - n_f, robots, environment, RULE_WITH_MINORITY))


def independent(a: float, robots: int, environment: int) -> float:
    """P(right) when each robot forages with probability a, patrols otherwise."""
    return sum(comb(robots, n) * a ** n * (1 - a) ** (robots - n)
               for n in range(robots + 1) if right(n, robots, environment))


def fixed_roles(r: float, f: float, robots: int) -> tuple[float, float]:
    """P(right in A), P(right in B) for teams drawn from readers r, foragers f, patrollers."""
    p = 1.0 - r - f
    out = [0.0, 0.0]
    for n_r, n_f in itertools.product(range(robots + 1), repeat=2):
        n_p = robots - n_r - n_f
        if n_p < 0:
            continue
        weight = (comb(robots, n_r) * comb(robots - n_r, n_f) * r ** n_r * f ** n_f
                  * p ** n_p)
        out[0] += weight * right(n_r + n_f, robots, ENV_A)
        out[1] += weight * right(n_f, robots, ENV_B)
    return out[0], out[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=5)
    parser.add_argument("--step", type=float, default=0.01)
    args = parser.parse_args()
    grid = [i * args.step for i in range(int(round(1 / args.step)) + 1)]
    a = max(grid, key=lambda x: independent(x, args.robots, ENV_A))
    print(f"independent deciders: right in {independent(a, args.robots, ENV_A):.3f} of Env A "
          f"trials at a = {a:.2f} (and of Env B at b = {1 - a:.2f})")
    r, f = max(((r, f) for r in grid for f in grid if r + f <= 1 + 1e-9),
               key=lambda rf: sum(fixed_roles(*rf, args.robots)))
    right_a, right_b = fixed_roles(r, f, args.robots)
    print(f"fixed roles drawn at random: right in {right_a:.3f} of Env A and {right_b:.3f} of "
          f"Env B trials at readers {r:.2f}, foragers {f:.2f}, patrollers {1 - r - f:.2f}")


if __name__ == "__main__":
    main()
