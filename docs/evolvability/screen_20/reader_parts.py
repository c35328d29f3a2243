"""Which part of a floor reader's genotype makes it pay: readers with one part swapped.

    python docs/evolvability/screen_20/reader_parts.py OWN.npy:ROBOT PARTNER.npy:ROBOT ... \
        --population RUN:GENERATION ... > parts.csv

OWN.npy's robot ROBOT is the reader studied (seed 1's, the best the eighteenth screen found);
each PARTNER is another reader. For every part of the genotype (`PARTS`: the weights from each
kind of sensor, the inter-neurons' and the motors' weights, the decay constants, each bias, the
gain) two hybrids are made: the reader with that part taken from the partner ("own with the
partner's PART") and the partner with that part taken from the reader ("partner with own
PART"). Each genotype, the readers included, is tested twice:

* in the reader's own team (OWN.npy with robot ROBOT replaced by it), on the post-evaluation's
  held-out trials: how often it forages in Env A and in Env B, and the team's M_bar;
* in the teams of each kept population (`--population RUN:GENERATION`, a run evolved with
  `evolution.population_every`), as `screen_19/reader_value.py` does: every robot of every
  group replaced by it in turn, scored on the trials evolution met that generation; its
  parent share (1: an average newcomer) and mean change of F_bar.
"""
import argparse
import csv
import sys
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(DOCS / "screen_19"), str(DOCS / "screen_17")]
from held_out import held_out, scores  # noqa: E402
from reader_value import group_robot, population_at, value_row  # noqa: E402

from taskalloc_ros.core import ctrnn  # noqa: E402
from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.postevaluation.evolvability import behaviour  # noqa: E402

# Sensor-neuron rows of the (16, 5) input matrix, in `sensors.sensor_neurons`' default order:
# 4 IR neurons, the floor, 3 green and 3 red camera sectors.
N_INTER = 5
PARTS = {
    "w_ir": slice(0, 4 * N_INTER),
    "w_floor": slice(4 * N_INTER, 5 * N_INTER),
    "w_green": slice(5 * N_INTER, 8 * N_INTER),
    "w_red": slice(8 * N_INTER, 11 * N_INTER),
    "w_inter": ctrnn.W_INTER,
    "w_motor": ctrnn.W_MOTOR,
    "tau": ctrnn.TAU,
    "beta_I": slice(ctrnn.BETA_I, ctrnn.BETA_I + 1),
    "beta_inter": ctrnn.BETA_INTER,
    "beta_O": slice(ctrnn.BETA_O, ctrnn.BETA_O + 1),
    "gain": slice(ctrnn.GAIN, ctrnn.GAIN + 1),
}
FIELDS = ["newcomer", "base", "part", "donor", "forages_A", "forages_B", "team_M_bar",
          "team_correct_A", "team_correct_B"]


def genotype(spec: str) -> tuple[str, np.ndarray]:
    name, group, robot = group_robot(spec)
    return name, group[robot]


def with_part(base: np.ndarray, donor: np.ndarray, part: slice) -> np.ndarray:
    hybrid = base.copy()
    hybrid[part] = donor[part]
    return hybrid


def candidates(own: tuple[str, np.ndarray], partners: list[tuple[str, np.ndarray]]):
    """(newcomer, base, part, donor, genotype) rows: the readers, then every hybrid."""
    yield own[0], own[0], "", "", own[1]
    for name, partner in partners:
        yield name, name, "", "", partner
    for name, partner in partners:
        for part, genes in PARTS.items():
            yield (f"own with the partner's {part}", own[0], part, name,
                   with_part(own[1], partner, genes))
            yield (f"partner with own {part}", name, part, own[0],
                   with_part(partner, own[1], genes))


def own_team_rows(team: np.ndarray, robot: int, genotypes: np.ndarray, cfg, per_type: int):
    """The reader's team with robot `robot` replaced by each genotype, on the held-out trials."""
    groups = np.repeat(team[None], len(genotypes), axis=0)
    groups[:, robot] = genotypes
    ev = held_out(groups, cfg, per_type)
    for g in range(len(genotypes)):
        b = behaviour(ev, g)
        s = scores(ev, g)
        yield {"forages_A": round(float(b["robot_forages_A"][robot]), 3),
               "forages_B": round(float(b["robot_forages_B"][robot]), 3),
               "team_M_bar": s["M_bar"], "team_correct_A": s["correct_A"],
               "team_correct_B": s["correct_B"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("own", help="GROUP.npy:ROBOT, the reader and its team")
    parser.add_argument("partners", nargs="+", help="GROUP.npy:ROBOT, other readers")
    parser.add_argument("--population", action="append", default=[], help="RUN:GENERATION")
    parser.add_argument("--config", type=Path, required=True,
                        help="the reader's run config (held-out trials of its run seed)")
    parser.add_argument("--per-type", type=int, default=20)
    args = parser.parse_args()
    own_name, own_team, own_robot = group_robot(args.own)
    rows = list(candidates((own_name, own_team[own_robot]), [genotype(p) for p in args.partners]))
    cfg = load_config(args.config)
    team_cols = own_team_rows(own_team, own_robot, np.stack([r[-1] for r in rows]), cfg,
                              args.per_type)
    populations = []
    for spec in args.population:
        run, generation, population = population_at(spec)
        populations.append((run, generation, population, load_config(run / "config.yaml")))
    pop_fields = [f"{kind}_{run.name}_{gen}" for run, gen, _, _ in populations
                  for kind in ("parent_share", "delta_F_bar")]
    out = csv.DictWriter(sys.stdout, FIELDS + pop_fields)
    out.writeheader()
    for (newcomer, base, part, donor, genes), team in zip(rows, team_cols):
        row = {"newcomer": newcomer, "base": base, "part": part, "donor": donor, **team}
        for run, gen, population, run_cfg in populations:
            v = value_row(run, gen, newcomer, population,
                          np.broadcast_to(genes, population["groups"].shape), run_cfg)
            row[f"parent_share_{run.name}_{gen}"] = v["parent_share"]
            row[f"delta_F_bar_{run.name}_{gen}"] = v["mean_delta_F_bar"]
        out.writerow(row)
        sys.stdout.flush()


if __name__ == "__main__":
    main()
