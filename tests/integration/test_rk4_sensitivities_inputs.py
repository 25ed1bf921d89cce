"""RK4 forward sensitivities of a model with a command input (the semi-active damper's valve
current): the core fills every input of a stage, so the Jacobian is that of the residual.

Expected: the sensitivity column equals the central difference of the weighted residual in the
parameter (an independent path through the simulator without sensitivities), to the difference's
own truncation error; before the fix the run wrote past a two-entry input buffer and crashed.
"""

from __future__ import annotations

import numpy as np
from shockheat.diagnosis import synthesize
from shockheat.fit import FitProblem


def test_rk4_sensitivity_of_a_command_driven_effect_matches_central_differences() -> None:
    m = synthesize(["semi_active_damper"], "vehicle", seed=5, duration=8.0, rate=200.0)
    problem = FitProblem([m], ["c1"], effects=("semi_active_damper",))
    ev = problem.evaluate(None, ["c1", "c_valve"])
    assert ev.jacobian is not None
    h = 1.0  # N s/(m A), on c_valve = 1000
    plus = problem.evaluate({"c_valve": 1000.0 + h}, ()).residual
    minus = problem.evaluate({"c_valve": 1000.0 - h}, ()).residual
    difference = (plus - minus) / (2 * h)
    assert np.linalg.norm(ev.jacobian[:, 1] - difference) < 1e-3 * np.linalg.norm(difference)
