"""Campaigns sharded by seed index: a process pool, a Dask LocalCluster and (when Ray is
installed, which CI does not do) a local Ray cluster through aerobat.executors.RayExecutor give
the single-process campaign bit for bit (every run record and every statistic; only the wall
time measures the machine)."""

from concurrent.futures import ProcessPoolExecutor

import pytest

import aerobat

RUNS, SEED = 12, 2026
SCENARIO = "paper"
OPTIONS = {"duration": 3.0, "dt": 2e-3}


def comparable(result):
    summary = dict(result.summary)
    summary.pop("wall_time_s")
    return summary, result.runs


@pytest.fixture(scope="module")
def single():
    return aerobat.campaign(SCENARIO, RUNS, SEED, **OPTIONS)


def test_the_single_process_campaign_counts_every_run(single):
    assert single.summary["runs"] == RUNS and single.summary["seed"] == SEED
    assert [int(r["run"]) for r in single.runs] == list(range(RUNS))
    assert single.summary["completed"] == RUNS
    # Different seeds perturb differently.
    other = aerobat.campaign(SCENARIO, RUNS, SEED + 1, **OPTIONS)
    assert other.runs[0]["mass_scale"] != single.runs[0]["mass_scale"]


@pytest.mark.parametrize("shards", [2, 5, RUNS])
def test_any_shard_count_gives_the_same_campaign(single, shards):
    assert comparable(aerobat.campaign(SCENARIO, RUNS, SEED, shards=shards, **OPTIONS)) == comparable(single)


def test_a_process_pool_gives_the_same_campaign(single):
    with ProcessPoolExecutor(max_workers=2) as pool:
        result = aerobat.campaign(SCENARIO, RUNS, SEED, executor=pool, shards=4, **OPTIONS)
    assert comparable(result) == comparable(single)


def test_a_dask_cluster_gives_the_same_campaign(single):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            result = aerobat.campaign(SCENARIO, RUNS, SEED, executor=client.get_executor(), shards=3, **OPTIONS)
    assert comparable(result) == comparable(single)


def test_a_ray_cluster_gives_the_same_campaign(single):
    ray = pytest.importorskip("ray")
    from aerobat.executors import RayExecutor

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        with RayExecutor(num_cpus=1, runtime_env={"env_vars": {"RAYON_NUM_THREADS": "1"}}) as executor:
            result = aerobat.campaign(SCENARIO, RUNS, SEED, executor=executor, shards=3, **OPTIONS)
        with pytest.raises(RuntimeError, match="after shutdown"):
            executor.submit(len, [])
    finally:
        ray.shutdown()
    assert comparable(result) == comparable(single)


def test_a_toml_file_travels_as_its_text(tmp_path):
    # A file without a `name` key, flown by workers that never see the file: named after its stem.
    scenario = tmp_path / "mine.toml"
    scenario.write_text(HOVER_TOML)
    with ProcessPoolExecutor(max_workers=1) as pool:
        remote = aerobat.campaign(scenario, 3, 1, executor=pool, dt=1e-2)
    local = aerobat.campaign(str(scenario), 3, 1, dt=1e-2)
    assert comparable(remote) == comparable(local)
    assert remote.summary["scenario"] == "mine"


HOVER_TOML = """
description = "hover with an initial offset"
duration = 1.0
[trajectory]
kind = "hover"
position = [0.0, 0.0, 1.0]
[heading]
kind = "fixed"
direction = [1.0, 0.0, 0.0]
[initial_error]
position = [0.3, 0.0, 0.0]
[campaign]
initial_position = 0.1
"""
