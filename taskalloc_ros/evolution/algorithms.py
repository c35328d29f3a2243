"""The three design methods of Section 6 as ask/tell optimisers over groups of genotypes.

Each algorithm knows nothing about how groups are evaluated:

    algorithm = make_algorithm(cfg)
    while algorithm.generation < generations:
        groups = algorithm.ask()                  # float64 (groups, R, genes)
        told = algorithm.tell(M_bar, L_bar)       # scores of those groups, arrays (groups,)

`ask()` returns the groups of the current generation and may be called again with the same
result until `tell()`; `tell()` scores them, returns what the generation was (`ToldGeneration`),
and breeds the next one. `save_state()` / `load_state()` hold everything, the bit-generator
state of the algorithm's one `numpy.random.Generator` included, so a restored algorithm continues
exactly as the original would have.

evo-aclonal-multi (NSGA-II) and its generations: generation 0 asks for the random parent
population P0; telling its scores ranks it (fronts, crowding) and breeds the offspring Q0 by
binary tournaments. Generation g >= 1 asks for Q(g-1) only; telling their scores runs the elitist
survival over P(g-1) + Q(g-1), whose survivors are generation g's population P(g), then breeds
Q(g) from P(g). With `evolution.multi_parent_scores: keep` parents keep the scores they were
told (they are not re-evaluated), so each generation evaluates as many groups as the population;
with `reevaluate`, generation g >= 1 asks for P(g-1) + Q(g-1) (twice the groups), all meeting
the same trial seeds, and survival uses those fresh scores, so a group that scored high by luck
does not stay on the front.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from taskalloc_ros.core.config import ConfigError
from taskalloc_ros.evolution import operators as op

CONDITIONS = ("clonal", "single", "multi")
CONDITION_CODES = {"clonal": 1, "single": 2, "multi": 3}
STATE_VERSION = 1


def condition_rng(seed: int, condition: str) -> np.random.Generator:
    """Return the algorithm's Generator, seeded from (seed, condition)."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), CONDITION_CODES[condition]]))


@dataclass(frozen=True)
class Variation:
    """Rates of crossover and mutation (Section 6.1), shared by the three conditions."""

    crossover_probability: float
    mutation_probability: float
    mutation_sigma: float
    mutation_unit: str

    @classmethod
    def from_config(cls, evolution: Mapping) -> "Variation":
        """Return the rates of the config's evolution section."""
        return cls(
            crossover_probability=evolution["crossover_probability"],
            mutation_probability=evolution["mutation_probability"],
            mutation_sigma=evolution["mutation_sigma"],
            mutation_unit=evolution["mutation_unit"],
        )

    def mutant(self, genotype: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Return genotype mutated by the configured operator (no crossover)."""
        return op.mutation(self.mutation_unit)(
            genotype, rng, probability=self.mutation_probability, sigma=self.mutation_sigma
        )

    def child(self, parent_a: np.ndarray, pick_parent_b, rng: np.random.Generator) -> np.ndarray:
        """Return one new genotype from parent_a (and a second parent if crossover happens)."""
        return op.reproduce(
            parent_a,
            pick_parent_b,
            rng,
            crossover_probability=self.crossover_probability,
            mutation_probability=self.mutation_probability,
            mutation_sigma=self.mutation_sigma,
            mutation_unit=self.mutation_unit,
        )


@dataclass(frozen=True)
class ToldGeneration:
    """One evaluated generation: its population, scores, best group and groups to archive.

    `best` indexes the best group (clonal: highest M_bar; single: highest F_bar; multi: the
    non-dominated group with the highest M_bar). `best_L` (multi only, else -1) is the
    non-dominated group with the highest L_bar. `archive` lists the groups the run archives:
    the best `archive_best_groups` (clonal, single) or every non-dominated group (multi), best
    first. `front` lists the non-dominated groups in (M_bar, L_bar), for every condition.
    """

    number: int
    groups: np.ndarray
    M_bar: np.ndarray
    L_bar: np.ndarray
    F_bar: np.ndarray
    best: int
    best_L: int
    archive: np.ndarray
    front: np.ndarray


def _check_scores(M_bar: Any, L_bar: Any, n: int) -> tuple[np.ndarray, np.ndarray]:
    M_bar = np.asarray(M_bar, dtype=float)
    L_bar = np.asarray(L_bar, dtype=float)
    if M_bar.shape != (n,) or L_bar.shape != (n,):
        raise ValueError(
            f"tell() expects M_bar and L_bar of shape ({n},), got {M_bar.shape} and {L_bar.shape}"
        )
    if not (np.all(np.isfinite(M_bar)) and np.all(np.isfinite(L_bar))):
        raise ValueError("tell() got a score that is NaN or infinite")
    return M_bar, L_bar


def _front_best(front: np.ndarray, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Return the front's indices sorted by `first` then `second`, both descending."""
    return front[np.lexsort((-second[front], -first[front]))]


class Algorithm:
    """What the three conditions share: sizes and rates from config, the Generator, the state."""

    condition = ""
    groups_key = ""

    def __init__(self, cfg: Mapping):
        evolution = cfg["evolution"]
        self.seed = int(evolution["seed"])
        self.n_groups = int(evolution[self.groups_key])
        self.robots = int(cfg["trial"]["robots"])
        self.genes = int(evolution["genes"])
        self.archive_best_groups = int(evolution["archive_best_groups"])
        self.variation = Variation.from_config(evolution)
        self.rng = condition_rng(self.seed, self.condition)
        self.generation = 0
        self.check(evolution)

    def check(self, evolution: Mapping) -> None:
        """Raise ConfigError when sizes in the evolution section do not fit together."""

    # --- ask/tell ------------------------------------------------------------------------
    def ask(self) -> np.ndarray:
        """Return the groups to evaluate now: float64 (groups, R, genes)."""
        return self._pending().copy()

    def tell(self, M_bar: Any, L_bar: Any) -> ToldGeneration:
        """Take the scores of the asked groups, return the told generation, breed the next."""
        M_bar, L_bar = _check_scores(M_bar, L_bar, self._pending().shape[0])
        told = self._tell(M_bar, L_bar)
        self.generation += 1
        return told

    def evaluations(self) -> int:
        """Return how many group evaluations the generations told so far took."""
        return self.generation * self.n_groups

    # --- state ---------------------------------------------------------------------------
    def save_state(self) -> dict:
        """Return the whole state: numpy arrays plus JSON-friendly values."""
        return {
            "version": STATE_VERSION,
            "condition": self.condition,
            "generation": self.generation,
            "rng": self.rng.bit_generator.state,
            **{key: value.copy() for key, value in self._arrays().items()},
        }

    def load_state(self, state: Mapping) -> None:
        """Restore a state returned by save_state() (of the same condition and sizes)."""
        if state.get("condition") != self.condition:
            raise ValueError(
                f"state is of condition {state.get('condition')!r}, not {self.condition!r}"
            )
        if int(state.get("version", -1)) != STATE_VERSION:
            raise ValueError(f"state version {state.get('version')!r} is not {STATE_VERSION}")
        arrays = {}
        for key, current in self._arrays().items():
            value = np.asarray(state[key])
            if value.shape != current.shape and not (current.size == 0 or value.size == 0):
                raise ValueError(
                    f"state array {key!r} has shape {value.shape}, not {current.shape}"
                )
            arrays[key] = value.astype(current.dtype, copy=True)
        self._set_arrays(arrays)
        self.rng.bit_generator.state = dict(state["rng"])
        self.generation = int(state["generation"])

    # --- per condition -------------------------------------------------------------------
    def _pending(self) -> np.ndarray:
        raise NotImplementedError

    def _tell(self, M_bar: np.ndarray, L_bar: np.ndarray) -> ToldGeneration:
        raise NotImplementedError

    def _arrays(self) -> dict[str, np.ndarray]:
        raise NotImplementedError

    def _set_arrays(self, arrays: dict[str, np.ndarray]) -> None:
        raise NotImplementedError


def new_team(formation: str, groups: np.ndarray, parent_group, variation: Variation,
             rng: np.random.Generator) -> np.ndarray:
    """Return one new heterogeneous group (R, genes) bred from `groups` (evolution.team_formation).

    `parent_group()` selects one old group (roulette wheel in evo-aclonal-single, a binary
    tournament in evo-aclonal-multi) and returns its index.
    - recomposed (Sections 6.2 and 6.3 as written): each new genotype from a random member of
      a group selected for it alone (crossed with a random member of another);
    - per_group: two groups selected once for the new group; each of its genotypes from a
      random member of the first (crossed with a random member of the second);
    - kept_teams (a diagnostic): member r from member r of the first group (crossed with
      member r of the second), so teams are inherited whole.
    """
    robots = groups.shape[1]

    def member(group: int) -> np.ndarray:
        return groups[group, int(rng.integers(robots))]

    if formation == "recomposed":
        def pick() -> np.ndarray:
            return member(parent_group())

        return np.stack([variation.child(pick(), pick, rng) for _ in range(robots)])
    first, second = parent_group(), parent_group()
    if formation == "per_group":
        return np.stack([variation.child(member(first), lambda: member(second), rng)
                         for _ in range(robots)])
    if formation == "kept_teams":
        return np.stack([variation.child(groups[first, r], lambda r=r: groups[second, r], rng)
                         for r in range(robots)])
    raise ConfigError(f"evolution.team_formation: {formation!r} is not one of "
                      "['recomposed', 'per_group', 'kept_teams']")


class _Truncated(Algorithm):
    """Shared by clonal and single: elitism plus selection among the best `truncation`."""

    def __init__(self, cfg: Mapping):
        evolution = cfg["evolution"]
        self.elites = int(evolution["elites"])
        self.truncation = int(evolution["truncation"])
        self.selection = str(evolution["selection"])
        super().__init__(cfg)

    def check(self, evolution: Mapping) -> None:
        n = self.n_groups
        if self.truncation > n:
            raise ConfigError(
                f"evolution.truncation ({self.truncation}) exceeds "
                f"evolution.{self.groups_key} ({n})"
            )
        if self.elites >= n:
            raise ConfigError(
                f"evolution.elites ({self.elites}) must be below evolution.{self.groups_key} ({n})"
            )
        if self.archive_best_groups > n:
            raise ConfigError(
                f"evolution.archive_best_groups ({self.archive_best_groups}) exceeds "
                f"evolution.{self.groups_key} ({n})"
            )

    def _told(self, groups, M_bar, L_bar, fitness) -> ToldGeneration:
        order = op.best_first(fitness)
        front = op.non_dominated_fronts(np.column_stack([M_bar, L_bar]))[0]
        return ToldGeneration(
            number=self.generation,
            groups=groups,
            M_bar=M_bar,
            L_bar=L_bar,
            F_bar=M_bar + L_bar,
            best=int(order[0]),
            best_L=-1,
            archive=order[: self.archive_best_groups].copy(),
            front=front,
        )

    def _parents(self, fitness: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (elite indices, indices of the best `truncation`, their selection weights)."""
        order = op.best_first(fitness)
        best = order[: self.truncation]
        return order[: self.elites], best, op.selection_weights(fitness[best], self.selection)


class EvoClonal(_Truncated):
    """evo-clonal (Section 6.1): homogeneous groups of clones of one genotype; fitness M_bar."""

    condition = "clonal"
    groups_key = "groups_clonal"

    def __init__(self, cfg: Mapping):
        super().__init__(cfg)
        self.genotypes = op.random_genotypes(self.rng, (self.n_groups, self.genes))

    def _pending(self) -> np.ndarray:
        return np.repeat(self.genotypes[:, None, :], self.robots, axis=1)

    def _tell(self, M_bar, L_bar) -> ToldGeneration:
        told = self._told(self._pending(), M_bar, L_bar, fitness=M_bar)
        elite, best, weights = self._parents(M_bar)

        def pick() -> np.ndarray:
            return self.genotypes[best[op.roulette_wheel(weights, self.rng)]]

        children = [self.genotypes[i].copy() for i in elite]
        while len(children) < self.n_groups:
            children.append(self.variation.child(pick(), pick, self.rng))
        self.genotypes = np.stack(children)
        return told

    def _arrays(self) -> dict[str, np.ndarray]:
        return {"genotypes": self.genotypes}

    def _set_arrays(self, arrays) -> None:
        self.genotypes = arrays["genotypes"]


class EvoAclonalSingle(_Truncated):
    """evo-aclonal-single (Section 6.2): heterogeneous groups, fitness F_bar = M_bar + L_bar."""

    condition = "single"
    groups_key = "groups_single"

    def __init__(self, cfg: Mapping):
        super().__init__(cfg)
        self.team_formation = str(cfg["evolution"]["team_formation"])
        self.plasticity_in_fitness = cfg["evolution"]["single_fitness"] == "M_bar_plus_L_bar"
        self.groups = op.random_genotypes(self.rng, (self.n_groups, self.robots, self.genes))

    def _pending(self) -> np.ndarray:
        return self.groups

    def _tell(self, M_bar, L_bar) -> ToldGeneration:
        fitness = M_bar + L_bar if self.plasticity_in_fitness else M_bar
        told = self._told(self.groups.copy(), M_bar, L_bar, fitness=fitness)
        elite, best, weights = self._parents(fitness)

        def parent_group() -> int:
            return int(best[op.roulette_wheel(weights, self.rng)])

        children = [self.groups[i].copy() for i in elite]
        while len(children) < self.n_groups:
            children.append(new_team(self.team_formation, self.groups, parent_group,
                                     self.variation, self.rng))
        self.groups = np.stack(children)
        return told

    def _arrays(self) -> dict[str, np.ndarray]:
        return {"groups": self.groups}

    def _set_arrays(self, arrays) -> None:
        self.groups = arrays["groups"]


class EvoAclonalMulti(Algorithm):
    """evo-aclonal-multi (Section 6.3): NSGA-II over (M_bar, L_bar) with group-level selection."""

    condition = "multi"
    groups_key = "groups_multi"

    def __init__(self, cfg: Mapping):
        super().__init__(cfg)
        self.reevaluate_parents = cfg["evolution"]["multi_parent_scores"] == "reevaluate"
        self.team_formation = str(cfg["evolution"]["team_formation"])
        shape = (self.n_groups, self.robots, self.genes)
        self.offspring = op.random_genotypes(self.rng, shape)
        self.parents = np.empty((0, self.robots, self.genes))
        self.parent_objectives = np.empty((0, 2))
        self.parent_rank = np.empty(0, dtype=np.int64)
        self.parent_crowding = np.empty(0)

    def check(self, evolution: Mapping) -> None:
        if self.n_groups < 2:
            raise ConfigError("evolution.groups_multi must be at least 2 (binary tournaments)")

    def _pending(self) -> np.ndarray:
        if self.reevaluate_parents:
            return np.concatenate([self.parents, self.offspring])
        return self.offspring

    def evaluations(self) -> int:
        if not self.reevaluate_parents or self.generation == 0:
            return self.generation * self.n_groups
        return (2 * self.generation - 1) * self.n_groups

    def _tell(self, M_bar, L_bar) -> ToldGeneration:
        pool = np.concatenate([self.parents, self.offspring])
        told = np.column_stack([M_bar, L_bar])
        if self.reevaluate_parents:
            objectives = told   # parents and offspring, all scored on this generation's seeds
        else:
            objectives = np.concatenate([self.parent_objectives, told])
        survivors, rank, crowding = op.nsga2_survival(objectives, self.n_groups, self.rng)
        self.parents = pool[survivors]
        self.parent_objectives = objectives[survivors]
        self.parent_rank = rank.astype(np.int64)
        self.parent_crowding = crowding
        told = self._told()
        self.offspring = self._breed()
        return told

    def _told(self) -> ToldGeneration:
        M_bar, L_bar = self.parent_objectives[:, 0].copy(), self.parent_objectives[:, 1].copy()
        front = np.flatnonzero(self.parent_rank == 0)
        by_M = _front_best(front, M_bar, L_bar)
        by_L = _front_best(front, L_bar, M_bar)
        return ToldGeneration(
            number=self.generation,
            groups=self.parents.copy(),
            M_bar=M_bar,
            L_bar=L_bar,
            F_bar=M_bar + L_bar,
            best=int(by_M[0]),
            best_L=int(by_L[0]),
            archive=by_M,
            front=np.sort(front),
        )

    def _breed(self) -> np.ndarray:
        def parent_group() -> int:
            return int(op.binary_tournament(self.parent_rank, self.parent_crowding, self.rng))

        return np.stack([
            new_team(self.team_formation, self.parents, parent_group, self.variation, self.rng)
            for _ in range(self.n_groups)
        ])

    def _arrays(self) -> dict[str, np.ndarray]:
        return {
            "offspring": self.offspring,
            "parents": self.parents,
            "parent_objectives": self.parent_objectives,
            "parent_rank": self.parent_rank,
            "parent_crowding": self.parent_crowding,
        }

    def _set_arrays(self, arrays) -> None:
        self.offspring = arrays["offspring"]
        self.parents = arrays["parents"].reshape(-1, self.robots, self.genes)
        self.parent_objectives = arrays["parent_objectives"].reshape(-1, 2)
        self.parent_rank = arrays["parent_rank"]
        self.parent_crowding = arrays["parent_crowding"]


ALGORITHMS = {cls.condition: cls for cls in (EvoClonal, EvoAclonalSingle, EvoAclonalMulti)}


def make_algorithm(cfg: Mapping) -> Algorithm:
    """Return the algorithm of cfg's evolution.condition, seeded from evolution.seed."""
    condition = cfg["evolution"]["condition"]
    if condition not in ALGORITHMS:
        raise ConfigError(f"evolution.condition: {condition!r} is not one of {list(CONDITIONS)}")
    return ALGORITHMS[condition](cfg)
