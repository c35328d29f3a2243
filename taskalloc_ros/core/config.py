"""Load and validate configuration: config/default.yaml is the schema, other files overlay it."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

LEAF_KEYS = {"default", "description", "min", "max", "choices", "length"}


class ConfigError(ValueError):
    """A config file or value is wrong; the message names the key and the file."""


def config_dir() -> Path:
    """Return the folder that holds default.yaml (the source tree or the installed share dir)."""
    here = Path(__file__).resolve()
    candidates = [here.parents[2] / "config"]
    try:
        from ament_index_python.packages import get_package_share_directory

        candidates.append(Path(get_package_share_directory("taskalloc_ros")) / "config")
    except Exception:  # noqa: BLE001 - ament index absent or package not installed there
        pass
    for candidate in candidates:
        if (candidate / "default.yaml").is_file():
            return candidate
    raise ConfigError(f"config/default.yaml not found (looked in {', '.join(map(str, candidates))})")


def _read_yaml(path: Path) -> Any:
    try:
        with open(path, encoding="utf-8") as handle:
            return yaml.safe_load(handle)
    except FileNotFoundError:
        raise ConfigError(f"{path}: config file not found") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: not valid YAML: {error}") from None


def _is_leaf(node: Any) -> bool:
    return isinstance(node, Mapping) and "default" in node and set(node) <= LEAF_KEYS


def _schema(path: Path) -> dict:
    raw = _read_yaml(path)
    if not isinstance(raw, Mapping):
        raise ConfigError(f"{path}: the schema must be a mapping of sections")
    return raw


def _defaults(schema: Mapping) -> dict:
    return {
        key: copy.deepcopy(node["default"]) if _is_leaf(node) else _defaults(node)
        for key, node in schema.items()
    }


def _type_ok(value: Any, default: Any) -> bool:
    if isinstance(default, bool):
        return isinstance(value, bool)
    if isinstance(default, int):
        return isinstance(value, int) and not isinstance(value, bool)
    if isinstance(default, float):
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if isinstance(default, str):
        return isinstance(value, str)
    if isinstance(default, list):
        if not isinstance(value, list):
            return False
        if default and all(not isinstance(d, list) for d in default):
            return all(_type_ok(v, default[0]) for v in value)
        return True
    return True


def _numbers(value: Any) -> Iterable[float]:
    if isinstance(value, list):
        for item in value:
            yield from _numbers(item)
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield value


def _check_leaf(key: str, value: Any, leaf: Mapping, source: str) -> Any:
    default = leaf["default"]
    where = f"{source}: {key}"
    if not _type_ok(value, default):
        raise ConfigError(
            f"{where}: expected {type(default).__name__} like {default!r}, got {value!r}"
        )
    if isinstance(default, float) and isinstance(value, int):
        value = float(value)
    if isinstance(default, list) and default and isinstance(default[0], float):
        value = [float(v) for v in value]
    if "length" in leaf and len(value) != leaf["length"]:
        raise ConfigError(f"{where}: expected {leaf['length']} items, got {len(value)}")
    if "choices" in leaf:
        items = value if isinstance(value, list) else [value]
        bad = [v for v in items if v not in leaf["choices"]]
        if bad:
            raise ConfigError(f"{where}: {bad[0]!r} is not one of {leaf['choices']}")
    for number in _numbers(value):
        if "min" in leaf and number < leaf["min"]:
            raise ConfigError(f"{where}: {number} is below the minimum {leaf['min']}")
        if "max" in leaf and number > leaf["max"]:
            raise ConfigError(f"{where}: {number} is above the maximum {leaf['max']}")
    return value


def _overlay(values: dict, schema: Mapping, overlay: Any, source: str, prefix: str = "") -> None:
    if not isinstance(overlay, Mapping):
        raise ConfigError(f"{source}: {prefix or 'top level'}: expected a mapping, got {overlay!r}")
    for key, value in overlay.items():
        dotted = f"{prefix}{key}"
        if key not in schema:
            known = ", ".join(sorted(schema))
            raise ConfigError(f"{source}: unknown key '{dotted}' (known here: {known})")
        node = schema[key]
        if _is_leaf(node):
            values[key] = _check_leaf(dotted, value, node, source)
        else:
            _overlay(values[key], node, value, source, dotted + ".")


class Config(Mapping):
    """A validated, read-only view of the whole configuration (sections of plain values)."""

    def __init__(self, values: dict, sources: list[str]):
        self._values = values
        self.sources = list(sources)

    def __getitem__(self, key: str) -> Any:
        return self._values[key]

    def __iter__(self):
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def get_path(self, dotted: str) -> Any:
        """Return the value at a dotted key such as 'trial.steps'."""
        node: Any = self._values
        for part in dotted.split("."):
            node = node[part]
        return node

    def to_dict(self) -> dict:
        """Return a deep copy as plain nested dicts."""
        return copy.deepcopy(self._values)

    def with_overrides(self, overrides: Mapping, source: str = "overrides") -> "Config":
        """Return a new Config with a nested mapping of overrides applied and validated."""
        values = self.to_dict()
        _overlay(values, load_schema(), overrides, source)
        return Config(values, self.sources + [source])

    def dump_yaml(self) -> str:
        """Return the resolved configuration as YAML (stable key order)."""
        return yaml.safe_dump(self._values, sort_keys=True, default_flow_style=None)

    def fingerprint(self) -> str:
        """Return a canonical JSON text identifying the configuration (for run folders)."""
        return json.dumps(self._values, sort_keys=True, separators=(",", ":"))


_SCHEMA_CACHE: dict[str, dict] = {}


def load_schema() -> dict:
    """Return the parsed schema (config/default.yaml)."""
    path = config_dir() / "default.yaml"
    key = str(path)
    if key not in _SCHEMA_CACHE:
        _SCHEMA_CACHE[key] = _schema(path)
    return _SCHEMA_CACHE[key]


def describe() -> list[tuple[str, Any, str]]:
    """Return (dotted key, default, description) for every parameter."""
    rows: list[tuple[str, Any, str]] = []

    def walk(node: Mapping, prefix: str) -> None:
        for key, child in node.items():
            if _is_leaf(child):
                rows.append((prefix + key, child["default"], child.get("description", "")))
            else:
                walk(child, prefix + key + ".")

    walk(load_schema(), "")
    return rows


def load_config(*paths: str | Path, overrides: Mapping | None = None) -> Config:
    """Return the defaults overlaid with each YAML file in order, then `overrides`."""
    schema = load_schema()
    values = _defaults(schema)
    sources = [str(config_dir() / "default.yaml")]
    for path in paths:
        path = Path(path)
        overlay = _read_yaml(path)
        if overlay is None:
            overlay = {}
        _overlay(values, schema, overlay, str(path))
        sources.append(str(path))
    if overrides:
        _overlay(values, schema, overrides, "overrides")
        sources.append("overrides")
    return Config(values, sources)
