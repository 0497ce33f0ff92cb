"""coxswain: guidance and control of underactuated unmanned surface vehicles.

Python bindings over the C++ library (docs/python.md): scenarios read and changed by their
dotted keys, runs, comparisons and campaigns with NumPy results, and the controllers and the
plant on their own for a loop written in Python.

    import coxswain
    r = coxswain.run("paper/straight-weak")
    r.metrics["iea_ye"], r["y_e"]          # a metric, a recorded column (a NumPy view)
"""

from ._core import (
    ActuatorLimits,
    AftcController,
    AnncController,
    Campaign,
    Comparison,
    Controller,
    ControllerContext,
    Issue,
    LosPidController,
    Measurement,
    ModelDeviation,
    OutputError,
    Result,
    Scenario,
    ScenarioError,
    Tuning,
    Vessel,
    VesselParams,
    VesselState,
    __version__,
    campaign,
    compare,
    controller_types,
    load,
    load_text,
    make_controller,
    measure,
    metric_names,
    run,
    shipped,
    shipped_text,
    tune,
    vessel_presets,
    wrap_to_pi,
)

__all__ = [
    "ActuatorLimits",
    "AftcController",
    "AnncController",
    "Campaign",
    "Comparison",
    "Controller",
    "ControllerContext",
    "Issue",
    "LosPidController",
    "Measurement",
    "ModelDeviation",
    "OutputError",
    "Result",
    "Scenario",
    "ScenarioError",
    "Tuning",
    "Vessel",
    "VesselParams",
    "VesselState",
    "campaign",
    "compare",
    "controller_types",
    "load",
    "load_text",
    "make_controller",
    "measure",
    "metric_names",
    "run",
    "shipped",
    "shipped_text",
    "tune",
    "vessel_presets",
    "wrap_to_pi",
]
