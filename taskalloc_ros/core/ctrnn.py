"""The controller: a CTRNN of 11 sensor, 5 inter and 2 motor neurons, equations (1)-(3).

Gene layout (103 genes in [0, 1]), and the same layout for the decoded parameters:
    [0:55]    w(sensor j -> inter i), row j = sensor neuron, column i = inter-neuron
    [55:80]   w(inter j -> inter i), the same way: [0:80] is one (16, 5) matrix whose rows
              are the 11 sensor neurons, then the 5 inter-neurons
    [80:90]   w(inter j -> motor m)
    [90:95]   tau of the 5 inter-neurons
    [95]      beta_I, the bias shared by the sensor neurons
    [96:101]  biases of the 5 inter-neurons
    [101]     beta_O, the bias shared by the motor neurons
    [102]     gain g of the sensor neurons
Weights and biases map linearly to their ranges, tau = 10^(a + (b - a) * gene), g linearly.
The decoded vector carries seven more entries: dT / tau of each inter-neuron, and the sensor
firing rate for inputs 0 and 1 (a camera bit is always one of these: rows of such inputs take
the rate from here instead of computing sigma again; the same bits either way).

The network functions work on *lanes*, one per robot: decoded parameters (N_DECODED, L),
state (N_STATE, L) and scratch (N_SCRATCH, L) have one column per robot, so every loop over
robots runs along memory and the engine, which puts the robots of several groups side by side,
gets vector instructions. A lone controller is one lane.
"""

from __future__ import annotations

import numpy as np

from .config import Config
from .jit import jitable_arrays
from .logistic import power_of_ten, sigmoid, sigmoid_rows
from .params import N_MOTOR, N_SENSOR_NEURONS

N_INTER = 5
N_GENES = 103
W_SENSOR = slice(0, 55)
W_INTER = slice(55, 80)
W_MOTOR = slice(80, 90)
TAU = slice(90, 95)
BETA_I = 95
BETA_INTER = slice(96, 101)
BETA_O = 101
GAIN = 102
DT_OVER_TAU = slice(103, 108)
RATE_AT_0, RATE_AT_1 = 108, 109
N_DECODED = 110
N_STATE = 2 * N_INTER  # rows: potentials y, then the firing rates sigma(y + beta) they give
N_RATES = N_SENSOR_NEURONS + N_INTER  # the firing rates that feed the inter-neurons
SIGMOID_WORK = N_RATES + N_MOTOR  # two rows that sigmoid_rows works in
N_SCRATCH = SIGMOID_WORK + 2  # rows: those rates, the motor neurons' inputs, sigmoid's work


def check_genotype(genes, name: str = "genotype") -> np.ndarray:
    """Return genes as a float64 (103,) array, or raise ValueError saying what is wrong."""
    array = np.asarray(genes, dtype=np.float64)
    if array.shape != (N_GENES,):
        raise ValueError(f"{name}: expected {N_GENES} genes, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: genes must be finite (found NaN or infinity at index "
                         f"{int(np.flatnonzero(~np.isfinite(array))[0])})")
    if array.min() < 0.0 or array.max() > 1.0:
        index = int(np.flatnonzero((array < 0.0) | (array > 1.0))[0])
        raise ValueError(f"{name}: genes must lie in [0, 1] (gene {index} is {array[index]})")
    return array


def decode_genotype(genes, cfg: Config) -> np.ndarray:
    """Return a genotype's network parameters (weights, tau, biases, gain, dT / tau, input rates)."""
    g = check_genotype(genes)
    ctrnn = cfg["ctrnn"]
    w_lo, w_hi = ctrnn["weight_range"]
    b_lo, b_hi = ctrnn["bias_range"]
    t_lo, t_hi = ctrnn["tau_exponent_range"]
    k_lo, k_hi = ctrnn["gain_range"]
    phys = np.empty(N_DECODED)
    phys[0:90] = w_lo + (w_hi - w_lo) * g[0:90]
    phys[TAU] = [power_of_ten(x) for x in t_lo + (t_hi - t_lo) * g[TAU]]
    phys[95:102] = b_lo + (b_hi - b_lo) * g[95:102]
    phys[GAIN] = k_lo + (k_hi - k_lo) * g[GAIN]
    phys[DT_OVER_TAU] = float(ctrnn["dt"]) / phys[TAU]
    phys[RATE_AT_0] = sigmoid(phys[GAIN] * 0.0 + phys[BETA_I])
    phys[RATE_AT_1] = sigmoid(phys[GAIN] * 1.0 + phys[BETA_I])
    return phys


def decode_group(genotypes, cfg: Config) -> np.ndarray:
    """Return the decoded parameters of a group's genotypes, one column per robot (N_DECODED, R)."""
    return np.ascontiguousarray(np.stack([decode_genotype(g, cfg) for g in genotypes], axis=1))


@jitable_arrays
def ctrnn_reset(phys, state, first, last):
    """Set the cell potentials of lanes first..last-1 to 0 (and the firing rates they imply)."""
    for j in range(N_INTER):
        for lane in range(first, last):
            state[j, lane] = 0.0
            state[N_INTER + j, lane] = sigmoid(phys[96 + j, lane])


@jitable_arrays
def sensor_neurons(phys, raw, table, counts, scratch):
    """Write sigma(g I_j + beta_I) of the 11 sensor neurons of every lane into scratch[0:11] (eq 1).

    I_j is the mean of the raw channels the config table gives sensor neuron j. A row whose
    inputs are all 0 or 1 (camera bits) takes the rates decoded for those inputs.
    """
    lanes = raw.shape[0]
    for j in range(N_SENSOR_NEURONS):
        for lane in range(lanes):
            scratch[j, lane] = 0.0
        for c in range(counts[j]):
            channel = table[j, c]
            for lane in range(lanes):
                scratch[j, lane] += raw[lane, channel]
        others = 0
        for lane in range(lanes):
            scratch[j, lane] = scratch[j, lane] / counts[j]
            others += (scratch[j, lane] != 0.0) & (scratch[j, lane] != 1.0)
        if others == 0:
            for lane in range(lanes):
                if scratch[j, lane] == 0.0:
                    scratch[j, lane] = phys[RATE_AT_0, lane]
                else:
                    scratch[j, lane] = phys[RATE_AT_1, lane]
            continue
        for lane in range(lanes):
            scratch[j, lane] = phys[GAIN, lane] * scratch[j, lane] + phys[BETA_I, lane]
        sigmoid_rows(scratch, j, j + 1, scratch, SIGMOID_WORK)


@jitable_arrays
def inter_neurons(phys, state, scratch):
    """Advance the 5 inter-neurons of every lane one forward-Euler step of eq (2)."""
    lanes = state.shape[1]
    for j in range(N_INTER):                  # the rates of the previous step feed this one
        for lane in range(lanes):
            scratch[N_SENSOR_NEURONS + j, lane] = state[N_INTER + j, lane]
    for i in range(N_INTER):
        for lane in range(lanes):
            net = 0.0
            for j in range(N_RATES):
                net += phys[j * N_INTER + i, lane] * scratch[j, lane]
            potential = state[i, lane] + phys[103 + i, lane] * (net - state[i, lane])
            state[i, lane] = potential
            state[N_INTER + i, lane] = potential + phys[96 + i, lane]
    sigmoid_rows(state, N_INTER, N_STATE, scratch, SIGMOID_WORK)


@jitable_arrays
def motor_neurons(phys, state, scratch, wheels):
    """Write every lane's wheel commands 2 sigma(sum w y + beta_O) - 1 into wheels (eq 3)."""
    lanes = state.shape[1]
    for m in range(N_MOTOR):
        for lane in range(lanes):
            total = 0.0
            for j in range(N_INTER):
                total += phys[80 + j * N_MOTOR + m, lane] * state[N_INTER + j, lane]
            scratch[N_RATES + m, lane] = total + phys[BETA_O, lane]
    sigmoid_rows(scratch, N_RATES, SIGMOID_WORK, scratch, SIGMOID_WORK)
    for m in range(N_MOTOR):
        for lane in range(lanes):
            wheels[lane, m] = 2.0 * scratch[N_RATES + m, lane] - 1.0


@jitable_arrays
def ctrnn_step(phys, state, raw, table, counts, scratch, wheels):
    """Advance every lane's network one step (eqs 1-3): raw (L, 18) in, wheels (L, 2) out."""
    sensor_neurons(phys, raw, table, counts, scratch)
    inter_neurons(phys, state, scratch)
    motor_neurons(phys, state, scratch, wheels)


class CTRNNController:
    """A robot controller: turns 18 raw sensor channels into (left, right) wheel commands."""

    _ctrnn_step = staticmethod(ctrnn_step)  # a subclass may put a compiled build here

    def __init__(self, genes, cfg: Config):
        from .params import sensor_neuron_table

        self.genes = check_genotype(genes)
        self.phys = decode_genotype(self.genes, cfg)[:, None]  # one lane: this robot
        self.table, self.counts = sensor_neuron_table(cfg)
        self.state = np.zeros((N_STATE, 1))
        ctrnn_reset(self.phys, self.state, 0, 1)
        self._scratch = np.zeros((N_SCRATCH, 1))
        self._wheels = np.zeros((1, N_MOTOR))

    def reset(self) -> None:
        """Set every cell potential to 0 (start of a t-sequence)."""
        ctrnn_reset(self.phys, self.state, 0, 1)

    def act(self, raw) -> tuple[float, float]:
        """Return the wheel commands for one step's raw sensor channels."""
        raw = np.ascontiguousarray(raw, dtype=np.float64).reshape(1, -1)
        self._ctrnn_step(self.phys, self.state, raw, self.table, self.counts, self._scratch,
                         self._wheels)
        return float(self._wheels[0, 0]), float(self._wheels[0, 1])
