"""The batch engine says when its first call compiles it (cold numba cache), and only then."""
import os
import shutil
import subprocess
import sys

import numpy as np

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.engine import batch

PROBE = ("from taskalloc_ros.engine import batch; print(batch.cache_is_cold()); "
         "batch.announce_compile()")


def probe(cache_root, code=PROBE):
    env = dict(os.environ, TASKALLOC_CACHE_DIR=str(cache_root))
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          timeout=300, check=True)


def warm_engine():
    cfg = load_config()
    evaluate_groups(np.full((1, 5, 103), 0.5), cfg, run_seed=0, sequences=["A"])


def test_an_empty_cache_is_cold_and_the_first_call_says_it_compiles(tmp_path):
    done = probe(tmp_path / "empty")
    assert done.stdout.strip() == "True"
    assert "compiling the batch engine, once, about 40 s" in done.stderr
    assert str(tmp_path / "empty") in done.stderr


def test_a_cold_engine_says_it_compiles_once_per_process_when_told_first(tmp_path):
    # as the main job does: announce, then evaluate (whose first call would announce again)
    done = probe(tmp_path / "empty", "from taskalloc_ros.engine import batch; "
                 "print(batch.announce_compile(), batch.announce_compile())")
    assert done.stdout.split() == ["True", "False"]
    assert done.stderr.count("compiling the batch engine") == 1


def test_a_warm_cache_says_nothing_in_this_process_or_a_new_one():
    warm_engine()
    assert not batch.cache_is_cold()
    root = batch.cache_dir().parents[1]  # <root>/numba/<fingerprint>
    done = probe(root)
    assert done.stdout.strip() == "False" and "compiling" not in done.stderr


def test_a_stale_index_is_cold(tmp_path):
    warm_engine()
    copy = tmp_path / "root" / "numba" / batch.cache_dir().name
    shutil.copytree(batch.cache_dir(), copy)
    assert probe(tmp_path / "root").stdout.strip() == "False"
    # the index now records another source stamp, as after an edit of batch.py
    probe(tmp_path / "root", "from taskalloc_ros.engine import batch; "
          "f = batch.run_jobs_compiled._cache._cache_file; overloads = f._load_index(); "
          "assert overloads; f._source_stamp = ('edited', 0); f._save_index(overloads)")
    done = probe(tmp_path / "root")
    assert done.stdout.strip() == "True" and "compiling the batch engine" in done.stderr
