"""What can robots that forage by chance score, without any coordination? A bound from eq. 4-6.

    python docs/evolvability/chance_bound.py [--return-share 1.0] [--teams | --gradient] > chance_bound.csv

Five robots each forage independently, with probability p_A in Env A and p_B in Env B, and
patrol otherwise (no robot does neither, no collisions). The number of foragers is then
binomial, and the expected U_ph2 (eq. 6) follows from the product's own allocation rule
(`core.fitness.allocation_score`, the config's trial.allocation_rule). Phases 1 and 3 score
2 x S1 x S3 (eq. 5) with every robot in the nest in Phase 1 and each forager back for
`--return-share` of Phase 3 (1.0: at once; a forager 100 cm out at full speed needs about 130
of Phase 3's 255-305 steps, about 0.5). Printed: the best environment-blind p (p_A = p_B),
the best pair (p_A, p_B), a grid of M_bar for p_A = 0.5 + d, p_B = 0.5 - d, and for
comparison the team of one forager that always forages and four patrollers (p = 1 for one
robot, 0 for the others: right in every Env B trial, never in Env A), and the teams on the
way from it to allocation: one or two foragers, k floor readers (forage in Env A, patrol in
Env B) and patrollers (`--teams`), which shows what each reader adds.
"""

import argparse
import csv
import sys
from math import comb

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.fitness import allocation_score
from taskalloc_ros.core.params import ENV_A, ENV_B, allocation_rule_code

ROBOTS = 5


def expected_m(p, environment, rule, return_share, chancers=ROBOTS):
    """Expected M_ev of one trial: `chancers` robots forage by chance, ~ Binomial(chancers, p),
    the others patrol."""
    total = 0.0
    for k in range(chancers + 1):
        chance = comb(chancers, k) * p ** k * (1 - p) ** (chancers - k)
        u = allocation_score(k, ROBOTS - k, ROBOTS, environment, rule)
        nest3 = 1.0 - k * (1.0 - return_share) / ROBOTS
        total += chance * (2.0 * nest3 + u)
    return total


def m_bar(p_a, p_b, rule, return_share, chancers=ROBOTS):
    """Expected M_bar over equally many Env A and Env B trials (eq. 4)."""
    return 0.5 * (expected_m(p_a, ENV_A, rule, return_share, chancers)
                  + expected_m(p_b, ENV_B, rule, return_share, chancers))


def floor_gradient(rule, return_share, step=0.01):
    """Print, for teams of k chance foragers (each foraging with probability p in both
    environments) and 5 - k patrollers, the slope of M_bar when every chance forager reads the
    floor a little, p_A = p + d and p_B = p - d, at d = 0 (> 0: the floor pays the right way,
    more foraging on Env A's dark grey; < 0: the wrong way), and the best environment-blind p
    of each team with its M_bar."""
    def team(k, p_a, p_b):
        return m_bar(p_a, p_b, rule, return_share, k)

    out = csv.writer(sys.stdout)
    out.writerow(["chance_foragers", "p", "M_bar", "slope_right_way"])
    for k in range(1, ROBOTS + 1):
        for p in (0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9):
            slope = (team(k, p + step, p - step) - team(k, p - step, p + step)) / (2 * step)
            out.writerow([k, p, round(team(k, p, p), 3), round(slope, 3)])
        best = max((team(k, q / 100, q / 100), q / 100) for q in range(101))
        out.writerow([k, f"best {best[1]}", round(best[0], 3), ""])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--return-share", type=float, default=1.0)
    parser.add_argument("--teams", action="store_true",
                        help="also the teams of one or two foragers, k readers and patrollers")
    parser.add_argument("--gradient", action="store_true",
                        help="instead: which way the floor pays a team of k chance foragers")
    args = parser.parse_args()
    rule = allocation_rule_code(load_config()["trial"]["allocation_rule"])
    if args.gradient:
        floor_gradient(rule, args.return_share)
        return

    def all_five(p_a, p_b):   # every robot forages by chance
        return m_bar(p_a, p_b, rule, args.return_share)

    grid = [i / 100 for i in range(101)]
    blind = max((all_five(p, p), p) for p in grid)
    best = max((all_five(a, b), a, b) for a in grid for b in grid)
    out = csv.writer(sys.stdout)
    out.writerow(["case", "p_A", "p_B", "M_bar"])
    out.writerow(["best environment-blind", blind[1], blind[1], round(blind[0], 3)])
    out.writerow(["best floor-reading", best[1], best[2], round(best[0], 3)])
    for d in (0.0, 0.05, 0.1, 0.15, 0.2, 0.25):
        out.writerow([f"0.5 +/- {d}", 0.5 + d, 0.5 - d, round(all_five(0.5 + d, 0.5 - d), 3)])
    one_forager = 0.5 * sum(2.0 * (1.0 - (1.0 - args.return_share) / ROBOTS)
                            + allocation_score(1, ROBOTS - 1, ROBOTS, env, rule)
                            for env in (ENV_A, ENV_B))
    out.writerow(["one forager + four patrollers", "", "", round(one_forager, 3)])
    if args.teams:
        for fixed in (1, 2):
            for readers in range(ROBOTS - fixed + 1):
                foragers = {ENV_A: fixed + readers, ENV_B: fixed}
                m = 0.5 * sum(2.0 * (1.0 - foragers[env] * (1.0 - args.return_share) / ROBOTS)
                              + allocation_score(foragers[env], ROBOTS - foragers[env], ROBOTS,
                                                 env, rule)
                              for env in (ENV_A, ENV_B))
                out.writerow([f"{fixed} foragers + {readers} readers + "
                              f"{ROBOTS - fixed - readers} patrollers", "", "", round(m, 3)])


if __name__ == "__main__":
    main()
