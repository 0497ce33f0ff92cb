"""coxswain.tune: the CLI's tuner from Python (docs/tune.md), the same result as `coxswain tune`."""
import pytest

import coxswain
from conftest import runs_alongside

STILL = """name: still
duration: 0.05
control_period: 0.01
vessel:
  preset: paper-usv
  limits: {tau_u_min: -1.0e-6, tau_u_max: 1.0e-6, tau_r_min: -1.0e-6, tau_r_max: 1.0e-6}
environment: {disturbance: {preset: none}}
initial_state: {x: -2, y: 3, psi_deg: 0, u: 0, v: 0, r: 0}
path: {type: straight, x0: 0, y0: 0, heading_deg: 90}
controller: {type: los-pid}
"""
# The vessel stands still, so ISE(y_e) = c (x - x0)^2: the minimum is at x0 = -2
# (tests/test_tune.cpp has the two-parameter version with draws).
SPEC = """seed: 3
budget: 60
scenarios:
  - {scenario: still.yaml}
parameters:
  - {key: path.x0, min: -10, max: 10, start: 6}
objective: {terms: {ise_ye: 1}}
optimizer:
  global: {algorithm: crs2_lm, fraction: 0.5}
  local: {algorithm: sbplx, initial_step: 0.1}
"""


@pytest.fixture
def spec(tmp_path):
    (tmp_path / "still.yaml").write_text(STILL)
    (tmp_path / "spec.yaml").write_text(SPEC)
    return tmp_path / "spec.yaml"


def test_tune_finds_the_minimum_and_equals_the_cli(spec, tmp_path, run_cli):
    seen = []
    t = coxswain.tune(spec, out=tmp_path / "py", threads=1, progress=seen.append)
    assert t.complete and t.keys == ["path.x0"]
    assert t.start == {"path.x0": 6.0}
    assert abs(t.best["path.x0"] + 2) < 1e-3
    assert t.objective["best"] < t.objective["start"] / 1000
    assert len(t.evals["objective"]) == t.evaluations <= 60
    assert t.evals["objective"].min() == t.objective["best"]
    assert t.evals["stage"][0] == "start" and t.evals["path.x0"][0] == 6.0
    assert [p["evaluations"] for p in seen] == list(range(1, 61))
    assert seen[-1]["best"] == t.objective["best"]
    run_cli("tune", spec, "--out", tmp_path / "cli", "--threads", "2", "--quiet", "--no-figures")
    for f in ("evals.csv", "tune.md", "tuned.yaml"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert t.markdown == (tmp_path / "cli" / "tune.md").read_text()


def test_a_bad_spec_raises_a_located_error(spec):
    spec.write_text(SPEC.replace("min: -10", "min: 10"))
    with pytest.raises(coxswain.ScenarioError) as e:
        coxswain.tune(spec)
    assert e.value.key_path == "parameters.0" and e.value.line == 6
    assert "expected min < max" in str(e.value)


def test_tune_lets_other_python_threads_go_on(spec):
    assert runs_alongside(lambda: coxswain.tune(spec, budget=10, threads=1))
