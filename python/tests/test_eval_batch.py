"""walkcompass.evaluate against `walkcompass eval --json`; walkcompass.batch locally and on Dask."""
import json

import distributed
import pandas as pd
import pytest

import walkcompass
from conftest import DATA, PALM, SAMPLE


def test_evaluate_equals_cli_json(cli, tmp_path):
    out = tmp_path / "eval.json"
    cli("eval", SAMPLE, DATA / "fixtures", DATA / "formats", "--json", out, "--json-no-events")
    expected = json.loads(out.read_text())
    got = walkcompass.evaluate(SAMPLE, DATA / "fixtures", DATA / "formats")
    assert got["report"]["groups"] == expected["groups"]
    assert got["report"]["heading_groups"] == expected["heading_groups"]
    assert got["report"]["confusion"] == expected["confusion"]
    local = got["local"].set_index(["dataset", "placement", "method"])
    for g in expected["groups"]:
        for method, stats in g["methods"].items():
            row = local.loc[(g["dataset"], g["placement"], method)]
            assert row["median_deg"] == stats["median_deg"] and row["n"] == stats["n"]
    assert set(got["local"]["method"]) == {"walkcompass", "PCA, oracle sign", "device y"}
    assert len(got["heading"]) == len(expected["heading_groups"]) > 0
    assert got["confusion"].loc["palm", "palm"] == 1
    assert len(got["skipped"]) == 2 and got["failed"].empty  # the raw Inria logs: no truth


def all_paths():
    return [SAMPLE, *sorted((DATA / "fixtures").iterdir()),
            *walkcompass.find_recordings(DATA / "formats")]


def test_batch_locally_equals_run():
    paths = all_paths()
    df = walkcompass.batch(paths, north="compass")
    assert list(df.columns) == ["path", *walkcompass.STEP_COLUMNS]
    with_steps = [str(p) for p in paths if len(walkcompass.run(p))]
    assert len(with_steps) >= 3 and list(dict.fromkeys(df["path"])) == with_steps
    for p in paths:
        one = df[df["path"] == str(p)].drop(columns="path").reset_index(drop=True)
        pd.testing.assert_frame_equal(one, walkcompass.run(p, north="compass"))


def test_batch_skip_lists_failures(tmp_path):
    df = walkcompass.batch([SAMPLE, tmp_path / "missing"], errors="skip")
    assert set(df["path"]) == {str(SAMPLE)}
    assert list(df.attrs["failed"]) == [str(tmp_path / "missing")]
    with pytest.raises(walkcompass.InputError):
        walkcompass.batch([SAMPLE, tmp_path / "missing"])


def test_batch_on_a_dask_cluster_equals_local(tmp_path):
    paths = all_paths()
    local = walkcompass.batch(paths, smooth=True)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, host="127.0.0.1",
                                  local_directory=str(tmp_path)) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        remote = walkcompass.batch(paths, client=client, smooth=True)
        pd.testing.assert_frame_equal(remote, local)
        with pytest.raises(walkcompass.InputError):
            walkcompass.batch([tmp_path / "missing"], client=client)
