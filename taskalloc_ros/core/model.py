"""Everything a trial needs from config, gathered once: parameters, IR angles and table, neuron map."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .config import Config
from .params import WorldParams, ir_axes, sensor_neuron_table, world_params
from .sensors import load_evorobot_table, no_ir_table


@dataclass(frozen=True, eq=False)
class Model:
    """The experiment's model as built from one validated config."""

    cfg: Config
    params: WorldParams
    ir_axes: np.ndarray
    ir_table: np.ndarray
    ir_table_meta: np.ndarray
    neuron_table: np.ndarray
    neuron_counts: np.ndarray

    @classmethod
    def from_config(cls, cfg: Config) -> "Model":
        """Build the model; a bad IR table or sensor-neuron map raises ValueError naming it."""
        table_file = cfg["sensors"]["ir_table_file"]
        table, meta = load_evorobot_table(table_file) if table_file else no_ir_table()
        neuron_table, neuron_counts = sensor_neuron_table(cfg)
        return cls(cfg, world_params(cfg), ir_axes(cfg), table, meta, neuron_table, neuron_counts)

    @property
    def robots(self) -> int:
        return int(self.cfg["trial"]["robots"])
