"""Run-folder storage: the bytes of result files, and writing them so that a kill never tears one.

Used by evolution (run folders, studies) and the post-evaluation (its files and the report).
Encoders return bytes, so a caller can write them atomically, append them to a log or digest
them; the same values always give the same bytes (a resumed run must end byte-identical to an
uninterrupted one). Plain numpy and the standard library only: no model, no ROS.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
from pathlib import Path
from typing import Iterable

import numpy as np

__all__ = ["fsync_dir", "write_atomic", "sha256", "number", "csv_line", "csv_bytes", "read_csv",
           "npy_bytes", "npz_bytes", "json_bytes"]


# --- writing --------------------------------------------------------------------------------


def fsync_dir(folder: Path) -> None:
    """Flush a folder's entries (new names, renames) to disk."""
    fd = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_atomic(path: Path, data: bytes) -> None:
    """Write a file so that it holds its old or its whole new content, even after SIGKILL."""
    temporary = path.with_name(f".{path.name}.tmp")
    with open(temporary, "wb") as handle:
        handle.write(data)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(temporary, path)
    fsync_dir(path.parent)


def sha256(path: Path) -> str:
    """Return the hex SHA-256 of a file."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


# --- text: numbers and CSV ------------------------------------------------------------------


def number(value: float) -> str:
    """Return a float as the shortest text that reads back to the same float."""
    return repr(float(value))


def csv_line(values) -> bytes:
    """Return one CSV line (no quoting needed: numbers and plain words only)."""
    return (",".join(str(v) for v in values) + "\n").encode("ascii")


def csv_bytes(header: Iterable[str], rows: Iterable[Iterable]) -> bytes:
    """Return CSV text (numbers and plain words) as bytes."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(list(header))
    for row in rows:
        writer.writerow([number(v) if isinstance(v, (float, np.floating)) else v for v in row])
    return buffer.getvalue().encode("utf-8")


def records_csv_bytes(records: list[dict]) -> bytes:
    """Return CSV bytes of records that share their keys: the first record's keys as header."""
    return csv_bytes(list(records[0]), [list(r.values()) for r in records])


def read_csv(path: Path) -> list[dict[str, str]]:
    """Return a CSV file's rows as {column: text}."""
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


# --- arrays and JSON ------------------------------------------------------------------------


def npy_bytes(array: np.ndarray) -> bytes:
    """Return the .npy encoding of an array."""
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    return buffer.getvalue()


def npz_bytes(**arrays) -> bytes:
    """Return the .npz encoding of some arrays."""
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def json_bytes(value, *, sort_keys: bool = True, default=None) -> bytes:
    """Return a value as indented JSON text with a final newline (keys sorted unless told)."""
    return (json.dumps(value, indent=2, sort_keys=sort_keys, default=default) + "\n").encode("utf-8")
