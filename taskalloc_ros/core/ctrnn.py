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
The decoded vector carries eight more entries: the sensor firing rates for inputs 0, 0.5 and 1
(camera bits, floor levels and silent IR pairs take these exact values, which spares most of
the exponentials) and dT / tau of each inter-neuron.
"""

from __future__ import annotations

import math

import numpy as np
from .jit import jitable, jitable_arrays

from .config import Config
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
RATE_AT_0, RATE_AT_HALF, RATE_AT_1 = 103, 104, 105
DT_OVER_TAU = slice(106, 111)
N_DECODED = 111
N_STATE = 2 * N_INTER  # potentials y, then the firing rates sigma(y + beta) they give
N_RATES = N_SENSOR_NEURONS + N_INTER  # the firing rates that feed the inter-neurons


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
    """Return the network parameters (weights, tau, biases, gain, cached rates) of a genotype."""
    g = check_genotype(genes)
    ctrnn = cfg["ctrnn"]
    w_lo, w_hi = ctrnn["weight_range"]
    b_lo, b_hi = ctrnn["bias_range"]
    t_lo, t_hi = ctrnn["tau_exponent_range"]
    k_lo, k_hi = ctrnn["gain_range"]
    phys = np.empty(N_DECODED)
    phys[0:90] = w_lo + (w_hi - w_lo) * g[0:90]
    phys[TAU] = 10.0 ** (t_lo + (t_hi - t_lo) * g[TAU])
    phys[95:102] = b_lo + (b_hi - b_lo) * g[95:102]
    phys[GAIN] = k_lo + (k_hi - k_lo) * g[GAIN]
    for slot, value in ((RATE_AT_0, 0.0), (RATE_AT_HALF, 0.5), (RATE_AT_1, 1.0)):
        phys[slot] = sensor_rate(phys[GAIN] * value + phys[BETA_I])
    phys[DT_OVER_TAU] = float(ctrnn["dt"]) / phys[TAU]
    return phys


@jitable
def sigmoid(x):
    """Return the firing rate sigma(x) = 1 / (1 + e^-x)."""
    if x < -700.0:
        return 0.0
    return 1.0 / (1.0 + math.exp(-x))


def sensor_rate(x: float) -> float:
    """Return sigma(x) computed exactly as the compiled network does."""
    return sigmoid(x)


@jitable
def sensor_firing_rate(value, gain, beta_i, rate_at_0, rate_at_half, rate_at_1):
    """Return sigma(g * I + beta_I) of one sensor neuron (eq 1), cached for I in {0, 0.5, 1}."""
    if value == 0.0:
        return rate_at_0
    if value == 1.0:
        return rate_at_1
    if value == 0.5:
        return rate_at_half
    return sigmoid(gain * value + beta_i)


@jitable_arrays
def ctrnn_reset(phys, state):
    """Set every robot's cell potentials to 0 (and the firing rates they imply)."""
    for r in range(phys.shape[0]):
        for j in range(N_INTER):
            state[r, j] = 0.0
            state[r, N_INTER + j] = sigmoid(phys[r, 96 + j])


@jitable_arrays
def ctrnn_step(phys, state, raw, table, counts, rates, wheels):
    """Advance every robot's network one Euler step (eqs 1-3); write (left, right) to wheels.

    phys, state, raw and wheels have one row per robot; state holds the 5 inter-neuron
    potentials y and their firing rates. The 11 sensor-neuron inputs I are the means of raw
    channels given by the config table. rates (16) is scratch space: the firing rates that
    feed the inter-neurons this step, 11 sensor neurons then the 5 inter-neurons' previous
    ones; the weight rows [0:80] are laid out in the same order (see the module docstring).
    """
    for r in range(phys.shape[0]):
        w = phys[r]
        for j in range(N_SENSOR_NEURONS):                      # eq (1): y_j = g I_j
            total = 0.0
            for c in range(counts[j]):
                total += raw[r, table[j, c]]
            rates[j] = sensor_firing_rate(total / counts[j], w[GAIN], w[BETA_I], w[RATE_AT_0],
                                          w[RATE_AT_HALF], w[RATE_AT_1])
        for j in range(N_INTER):
            rates[N_SENSOR_NEURONS + j] = state[r, N_INTER + j]
        for i in range(N_INTER):                               # eq (2), forward Euler
            net = 0.0
            for j in range(N_SENSOR_NEURONS + N_INTER):
                net += w[j * N_INTER + i] * rates[j]
            potential = state[r, i] + w[106 + i] * (net - state[r, i])
            state[r, i] = potential
            state[r, N_INTER + i] = sigmoid(potential + w[96 + i])
        for m in range(N_MOTOR):                               # eq (3)
            total = 0.0
            for j in range(N_INTER):
                total += w[80 + j * N_MOTOR + m] * state[r, N_INTER + j]
            wheels[r, m] = 2.0 * sigmoid(total + w[BETA_O]) - 1.0


class CTRNNController:
    """A robot controller: turns 18 raw sensor channels into (left, right) wheel commands."""

    _ctrnn_step = staticmethod(ctrnn_step)  # a subclass may put a compiled build here

    def __init__(self, genes, cfg: Config):
        from .params import sensor_neuron_table

        self.genes = check_genotype(genes)
        self.phys = decode_genotype(self.genes, cfg)[None, :]  # one row: this robot
        self.table, self.counts = sensor_neuron_table(cfg)
        self.state = np.zeros((1, N_STATE))
        ctrnn_reset(self.phys, self.state)
        self._rates = np.zeros(N_RATES)
        self._wheels = np.zeros((1, N_MOTOR))

    def reset(self) -> None:
        """Set every cell potential to 0 (start of a t-sequence)."""
        ctrnn_reset(self.phys, self.state)

    def act(self, raw) -> tuple[float, float]:
        """Return the wheel commands for one step's raw sensor channels."""
        raw = np.ascontiguousarray(raw, dtype=np.float64).reshape(1, -1)
        self._ctrnn_step(self.phys, self.state, raw, self.table, self.counts, self._rates,
                         self._wheels)
        return float(self._wheels[0, 0]), float(self._wheels[0, 1])
