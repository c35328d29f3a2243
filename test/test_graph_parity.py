"""Parity: a group evaluated through the node graph gives the batch engine's records."""
import json
import sys

import numpy as np
import pytest

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from graph_helpers import plain, random_group, short_config  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.evaluate import evaluate_groups  # noqa: E402
from taskalloc_ros.core.randomness import STREAM_DEMO, STREAM_EVOLUTION  # noqa: E402
from taskalloc_ros.graph.launcher import ProcessGraph, graph_specs, write_config  # noqa: E402


def test_full_length_group_through_separate_processes_gives_the_batch_engines_records(tmp_path):
    cfg = load_config()  # the paper's trial length: 900 steps
    group = random_group(1)
    np.save(tmp_path / "group.npy", group)
    result_file = tmp_path / "result.json"
    with ProcessGraph(tmp_path, log_dir=tmp_path / "logs") as graph:
        graph.start_all(graph_specs(
            robots=5, config_file=write_config(cfg, tmp_path),
            group_file=str(tmp_path / "group.npy"),
            manager={"mode": "evaluate", "sequences": ["ABA", "BAB"], "seed": 7,
                     "result_file": str(result_file)}))
        assert graph.wait("evolution_manager", timeout=150) == 0
    got = json.loads(result_file.read_text())
    ref = evaluate_groups(group, cfg, run_seed=7, stream=STREAM_DEMO, sequences=["ABA", "BAB"])
    expected = [r.to_dict() for r in ref.records(0)]
    assert plain(got["trials"], expected[0].keys()) == plain(expected, expected[0].keys())
    assert got["M_bar"] == ref.M_bar[0] and got["L_bar"] == ref.L_bar[0]
    assert all(t["stalled_steps"] == [0] * 5 and t["rejected_commands"] == [0] * 5
               for t in got["trials"])
    assert [t["steps_run"] for t in got["trials"]] == [r["steps_run"] for r in expected]


@pytest.mark.parametrize("processes, compiled", [(False, True), (False, False), (True, True)],
                         ids=["one_process", "one_process_plain_python", "processes"])
def test_evaluate_groups_graph_swaps_genotypes_and_matches_without_common_random_numbers(
        processes, compiled):
    from taskalloc_ros.graph.evaluator import close_graphs, evaluate_groups_graph

    cfg = short_config(evaluation={"common_random_numbers": False}, graph={"compiled": compiled})
    groups = np.stack([random_group(s) for s in (2, 3, 4)])
    try:
        got = evaluate_groups_graph(groups, cfg, run_seed=4, generation=3,
                                    stream=STREAM_EVOLUTION, sequences=["ABA", "BAB"],
                                    processes=processes)
    finally:
        close_graphs()
    ref = evaluate_groups(groups, cfg, run_seed=4, generation=3, stream=STREAM_EVOLUTION,
                          sequences=["ABA", "BAB"])
    assert [got.records(g) for g in range(3)] == [ref.records(g) for g in range(3)]
    np.testing.assert_array_equal(got.M_bar, ref.M_bar)
    np.testing.assert_array_equal(got.L_bar, ref.L_bar)
