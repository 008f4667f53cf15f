"""holotrack: real-time trajectory tracking for redundant arms under holonomic constraints.

The C++ library through pybind11 (module holotrack._core): arrays in and out are numpy, units in SI (m, rad,
s) as the names say. Rows of logged arrays are samples t_k = k T.

    import holotrack
    s = holotrack.load_scenario("examples/thesis/scleronomic_experiment.yaml")
    J = s.robot.jacobian(s.start_q)               # 6 x n, base frame
    logs = s.run()                                # {label: {"t_s", "e_m", "theta_rad", ..., "metrics"}}
    u, info = s.controller("sqp").step(s.start_q, 0.0, 0 * s.start_q)
    holotrack.study("examples/study/scleronomic_latency_offset.yaml", out="out/study")  # on Dask (docs/study.md)
"""
from ._core import (  # noqa: F401
    Controller,
    Error,
    Robot,
    Scenario,
    __version__,
    load_scenario,
    load_urdf,
    yoshikawa,
)


def run(path, methods=(), plant=None, overrides=None):
    """Closed-loop runs of a scenario file: {label: dict of numpy arrays}. plant overrides plant.type."""
    overrides = dict(overrides or {})
    if plant is not None:
        overrides["plant.type"] = plant
    return load_scenario(str(path), overrides).run(list(methods))


def sweep(path, method, a, b=(), jobs=1, plant=None, overrides=None, max_abs_error_m=0.005):
    """One run per weight of a method block (Scenario.sweep): dict of numpy arrays."""
    overrides = dict(overrides or {})
    if plant is not None:
        overrides["plant.type"] = plant
    return load_scenario(str(path), overrides).sweep(method, list(a), list(b), jobs, max_abs_error_m)


from .study import study  # noqa: E402,F401  robustness studies on Dask (docs/study.md)
