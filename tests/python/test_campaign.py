"""coxswain.campaign: the runs table as arrays, equal to the CLI's runs.csv and to single runs."""
import csv
import math

import numpy as np
import pytest

import coxswain
from conftest import runs_alongside

SECTION = """
campaign:
  runs: 4
  seed: 7
  vary:
    initial_state.y: {uniform: [-10, 10]}
  grid:
    controller.type: [aftc, los-pid]
"""
SHORT = {"duration": 20}


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("campaign") / "mc.yaml"
    path.write_text(coxswain.shipped_text("paper/straight-weak") + SECTION)
    return path


@pytest.fixture(scope="module")
def table(scenario_file):
    return coxswain.campaign(scenario_file, set=SHORT, threads=2)


def test_the_table_is_the_clis_runs_csv(table, scenario_file, run_cli, tmp_path):
    run_cli("campaign", scenario_file, "--set", "duration=20", "--threads", "2", "--quiet",
            "--out", tmp_path / "cli")
    with open(tmp_path / "cli" / "runs.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == table.columns
    assert table.rows == len(rows) - 1 == table.total_runs == 8
    for j, name in enumerate(table.columns):
        column = table[name]
        for i, row in enumerate(rows[1:]):
            cell = row[j]
            if column.dtype.kind == "f":
                assert (math.isnan(column[i]) and cell == "") or column[i] == float(cell), name
            else:
                assert str(column[i]) == cell, name
    assert table.json.strip() == (tmp_path / "cli" / "campaign.json").read_text().strip()
    assert table["run"].dtype == np.int64 and list(table["run"]) == list(range(8))
    assert table["controller.type"].dtype.kind == "U" and table["iea_ye"].dtype == np.float64


def test_each_row_is_the_run_of_its_values(table, scenario_file):
    for i in (0, 5):
        values = {"initial_state.y": table["initial_state.y"][i],
                  "controller.type": table["controller.type"][i]}
        r = coxswain.run(scenario_file, set={**SHORT, **values})
        assert table["status"][i] == r.status
        for name in coxswain.metric_names():
            a, b = table[name][i], r.metrics[name]
            assert (math.isnan(a) and math.isnan(b)) or a == b, name


def test_one_thread_gives_the_table_of_two(table, scenario_file):
    one = coxswain.campaign(coxswain.load(scenario_file, set=SHORT), threads=1)
    for name in table.columns:
        assert np.array_equal(one[name], table[name], equal_nan=one[name].dtype.kind == "f")


def test_summary_and_counts(table):
    assert table.complete and table.counts == {"total": 8, "done": 8, "ok": 8, "diverged": 0,
                                               "invalid": 0, "faulted": 0}
    assert table.seed == table.summary["seed"] == 7 and table.out == ""
    stats = table.summary["metrics"]["iea_ye"]  # campaign.json's statistics, of these very rows
    assert stats["n"] == 8 and stats["min"] == table["iea_ye"].min()
    assert stats["max"] == table["iea_ye"].max()
    assert stats["mean"] == pytest.approx(table["iea_ye"].mean(), rel=1e-15)


def test_progress_out_and_stop(scenario_file, tmp_path):
    seen = []
    c = coxswain.campaign(scenario_file, runs=2, set=SHORT, threads=1, out=tmp_path / "kept",
                          progress=seen.append)
    assert seen and seen[-1]["done"] == c.total_runs == 4
    assert (tmp_path / "kept" / "runs.csv").exists() and c.out == str(tmp_path / "kept")
    with pytest.raises(coxswain.OutputError, match="--force"):  # results there: not overwritten
        coxswain.campaign(scenario_file, runs=2, set=SHORT, out=tmp_path / "kept")

    def stop(p):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        coxswain.campaign(scenario_file, runs=50, set=SHORT, threads=1, out=tmp_path / "cut",
                          progress=stop)
    # The completed runs stay; resume completes the campaign to the table of a whole run.
    done = coxswain.campaign(scenario_file, runs=50, set=SHORT, threads=2, out=tmp_path / "cut",
                             resume=True)
    assert done.complete and done.resumed >= 1 and done.rows == 100


def test_bad_sections_are_located(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(coxswain.shipped_text("paper/straight-weak")
                    + "campaign:\n  vary:\n    initial_state.yy: {uniform: [-1, 1]}\n")
    with pytest.raises(coxswain.ScenarioError) as info:
        coxswain.campaign(path)
    assert info.value.file == str(path) and info.value.line is not None
    assert "did you mean 'y'" in str(info.value)


def test_a_campaign_lets_other_python_threads_go_on(scenario_file):
    assert runs_alongside(lambda: coxswain.campaign(scenario_file, runs=20, set=SHORT, threads=1))
