"""Is there a genotype whose five clones allocate? CMA-ES on the clonal condition's one genotype.

    python docs/evolvability/screen_25/clone_search.py --start random|RUN_OR_NPY[:ROBOT] \
        [--iterations 400] [--seed 1] [--per-type 4] [--search cma|mutation] \
        [--out genes.npy] > log

Every run of evo-clonal at the defaults stays home (best group 3.00-3.03 held-out, five
runs), where the paper's median is 5.26 and five clones that stand still, turn when Phase 2
begins and forage if the red light comes into view within a floor-dependent fraction of a
turn score 5.09 (screen_24/heading_allocator.py, a hand-built clock beside an evolved
forager's network). This asks whether the gene space holds such clones, with a stronger
search than the paper's algorithm: the group is five copies of one genotype X, and X alone
is searched over its 103 genes in [0, 1] by CMA-ES (`reader_search.py`'s search, the `cma`
package) or by its (1 + 16) climb with the paper's mutation operator, from a random
genotype, a run's tested best group (`postevaluation/best_group.npy`) or a `.npy` of groups
or genes, robot ROBOT of it (default 0).

The model is the defaults' (the shipped group --model's config: evo-aclonal-multi seed 1,
IR x 2, noise 0.10). Each iteration scores every candidate's clones on new evolution-stream
trials (`--per-type` ABA + as many BAB t-sequences, the same for all candidates); the
fitness is M_bar, evo-clonal's. Printed: the start's clones and, at the end, the search's
mean and best-scored candidate, on the held-out stream (E = 80): M_bar, share correct in A
and B, foragers per trial in A and B.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from reader_search import cma_search, mutation_search, score  # noqa: E402

from taskalloc_ros.core.randomness import STREAM_EVOLUTION, STREAM_POSTEVALUATION  # noqa: E402
from taskalloc_ros.postevaluation.evolvability import behaviour  # noqa: E402
from taskalloc_ros.postevaluation.shipped import find_shipped  # noqa: E402

ROBOTS = 5
MODEL = "evo-aclonal-multi_ir_peak2_noise10_seed1_gen2484"   # the defaults' model


def clones(x) -> np.ndarray:
    return np.repeat(np.asarray(x, dtype=np.float64)[None, :], ROBOTS, axis=0)


def start_genes(start: str, seed: int, genes: int) -> np.ndarray:
    """A random genotype, or robot ROBOT of a run's tested best group or of a .npy."""
    if start == "random":
        return np.random.default_rng(seed).random(genes)
    path, _, robot = start.partition(":")
    path = Path(path)
    if path.is_dir():
        path = path / "postevaluation" / "best_group.npy"
    array = np.load(path)
    return array if array.ndim == 1 else array[int(robot or 0)]


def describe(ev, i: int = 0) -> str:
    b = behaviour(ev, i)
    return (f"M_bar {ev.M_bar[i]:.3f}, correct A {b['correct_A']:.2f}, B {b['correct_B']:.2f}, "
            f"foragers A {b['foragers_A']:.2f}, B {b['foragers_B']:.2f}, "
            f"collisions {b['collisions_per_trial']:.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--start", default="random")
    parser.add_argument("--model", default=MODEL,
                        help="a shipped group whose config is the model searched in")
    parser.add_argument("--iterations", type=int, default=400)
    parser.add_argument("--sigma", type=float, default=0.15)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--per-type", type=int, default=4)
    parser.add_argument("--search", choices=["cma", "mutation"], default="cma")
    parser.add_argument("--mutants", type=int, default=16)
    parser.add_argument("--out", help="write the best-scored X's genes here (.npy)")
    args = parser.parse_args()

    cfg = find_shipped(args.model).cfg
    x0 = start_genes(args.start, args.seed, int(cfg["evolution"]["genes"]))
    held_out = lambda x: score([clones(x)], cfg, args.seed, 0, STREAM_POSTEVALUATION, 40)  # noqa: E731
    print(f"start {args.start} cloned, held-out (E = 80): {describe(held_out(x0))}", flush=True)
    search = cma_search if args.search == "cma" else mutation_search
    finals = search(x0, args, lambda xs, it: np.asarray(score(
        [clones(x) for x in xs], cfg, args.seed, it, STREAM_EVOLUTION, args.per_type).M_bar), cfg)
    for name, x in finals:
        print(f"{name}, held-out (E = 80): {describe(held_out(x))}", flush=True)
    if args.out:
        np.save(args.out, finals[-1][1])


if __name__ == "__main__":
    main()
