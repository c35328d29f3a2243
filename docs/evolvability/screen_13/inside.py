"""What memory a group's networks hold: each inter-neuron's time constant, self-weight and floor weight.

    python docs/evolvability/screen_13/inside.py GROUP.npy RUN_CONFIG.yaml > inside.md

One row per robot and inter-neuron (eq. 2): tau (s), the self-weight w_ii (a neuron with
w_ii > 4 is bistable, a latch; with weights in [-4, 4] none can be), the weight from the floor
neuron, and the share of a trial's nest floor it still holds 4 s after leaving the nest,
exp(-4 / tau) (a leaky memory: 4 s at full speed is 32 cm, about the white between the nest
and the foraging site). The robots' gain g and sensor bias beta_I head each block.
"""

import math
import sys

import numpy as np

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.ctrnn import BETA_I, GAIN, N_INTER, TAU, W_INTER, decode_genotype
from taskalloc_ros.postevaluation.probe import floor_weights

LEFT_AFTER_S = 4.0


def rows(phys: np.ndarray, w_floor: list[float]) -> list:
    """(inter-neuron, tau, self-weight, floor weight, share held LEFT_AFTER_S after leaving)
    of one robot's decoded network, given its weights from the floor's sensor neuron."""
    tau, recurrent = phys[TAU], phys[W_INTER].reshape(N_INTER, N_INTER)  # [from, to]
    return [(i, tau[i], recurrent[i, i], w_floor[i], math.exp(-LEFT_AFTER_S / tau[i]))
            for i in range(N_INTER)]


def main(group_path: str, config_path: str) -> None:
    cfg = load_config(config_path)
    group = np.load(group_path)
    print(f"# Inside `{group_path}`\n")
    print(f"weights {cfg['ctrnn']['weight_range']}, biases {cfg['ctrnn']['bias_range']}, "
          f"tau exponent {cfg['ctrnn']['tau_exponent_range']}\n")
    print("| robot | g | beta_I | inter | tau (s) | w_ii | w(floor) | held 4 s after leaving |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r, genes in enumerate(group):
        phys = decode_genotype(genes, cfg)
        for i, tau, w_self, w_floor, held in rows(phys, floor_weights(genes, cfg)):
            head = f"{r} | {phys[GAIN]:.2f} | {phys[BETA_I]:+.2f}" if i == 0 else " | | "
            print(f"| {head} | {i} | {tau:.2f} | {w_self:+.2f} | {w_floor:+.2f} | {held:.2f} |")


if __name__ == "__main__":
    main(*sys.argv[1:3])
