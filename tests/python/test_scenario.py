"""A Scenario is read and changed with the YAML's dotted keys."""
import numpy as np
import pytest

import coxswain


def test_keys_hold_the_file_the_overrides_and_the_defaults():
    s = coxswain.load("paper/straight-weak", set={"vessel.m11": 210.5})
    assert s["vessel.m11"] == 210.5  # override
    assert s["path.heading_deg"] == 45.0  # file, in the key's unit
    assert s["controller.annc.k_s"] == 10.0  # default
    assert s["integrator.substeps"] == 1 and isinstance(s["integrator.substeps"], int)
    assert s["output.lyapunov"] is False  # off by default (docs/performance.md)
    assert s["controller.type"] == "aftc"
    assert s["vessel.preset"] == "paper-usv"
    assert len(s) == len(s.keys()) == len(s.to_dict()) > 100
    assert list(s) == s.keys()
    assert "path.radius" not in s and s.get("path.radius", 3) == 3


def test_a_change_is_validated_and_takes_effect():
    s = coxswain.load("paper/straight-weak")
    before = coxswain.run(s).metrics["iea_ye"]
    s["initial_state.y"] = 20
    assert s["initial_state.y"] == 20.0
    assert s.initial_state.y == 20.0
    assert coxswain.run(s).metrics["iea_ye"] > before  # starting further off costs more
    s["initial_state.y"] = 5  # the same key again replaces the earlier override
    assert s.overrides == ["initial_state.y=5"]
    assert coxswain.run(s).metrics["iea_ye"] == before


def test_values_of_every_python_type():
    s = coxswain.load("paper/straight-weak")
    s["output.lyapunov"] = True
    s["output.record_every"] = np.int64(5)
    s["controller.aftc.k_psi"] = np.float64(0.1) + 0.2  # shortest round trip: exact
    assert s["controller.aftc.k_psi"] == 0.1 + 0.2
    r = coxswain.run(s)
    assert "lyapunov_V" in r and r.rows == 200 * 100 // 5 + 1
    # A list value (a flow sequence in YAML).
    w = coxswain.load_text("path: {type: waypoints, points: [[0, 0], [10, 0]]}\nduration: 20\n")
    w["path.points"] = [[0, 0], [50, 0], [50, 50]]
    assert w["path.type"] == "waypoints"
    assert coxswain.ControllerContext.from_scenario(w).path_point(50.0 + 100.0)[0] == 50.0


def test_copy_is_independent():
    s = coxswain.load("paper/straight-weak")
    t = s.copy(set={"duration": 10})
    assert t["duration"] == 10.0 and s["duration"] == 200.0
    r = coxswain.run(s, set={"duration": 20})  # run() with set= copies too
    assert r.t_end == pytest.approx(20.0) and s["duration"] == 200.0
    assert r.scenario["duration"] == 20.0


def test_load_text_and_the_shipped_texts():
    text = coxswain.shipped_text("paper/curve-weak")
    a = coxswain.load_text(text, source="mine.yaml")
    b = coxswain.load("paper/curve-weak")
    assert a.file == "mine.yaml" and a.origin == ""
    assert a.to_dict() == b.to_dict()
    a["duration"] = 5  # a scenario from text reloads from its text
    assert a["duration"] == 5.0
