"""Single shooting of the quarter car over a road record: the model's own rhs, integrated by RK4.

The design problem needs, for a damper parameter vector ``p``, the heat and the ride metrics of a
whole drive, with exact first and second derivatives. :class:`ShootingTranscription` builds them
from :meth:`QuarterCar.symbolic` (no second copy of the equations):

- the Demić–Belingardi damper's switch between rebound and compression, ``k23 = k_rebound if
  dv > 0 else k_compression`` (eq. 3), is smoothed inside the problem only (``blend_switch``; a
  damper with its own smoothing, such as :class:`~shockheat.model.elements.PiecewiseLinearDamper`
  with ``smoothing > 0``, runs as it is). The model's rhs is affine in the
  damper force and the force is affine in ``k23``, so the blend of two evaluations of the model's
  own rhs, ``σ f(p | k23 = k_rebound) + (1 - σ) f(p | k23 = k_compression)`` with
  ``σ = (1 + tanh(dv / dv_smooth)) / 2``, is one evaluation with both coefficients set to
  ``σ k_rebound + (1 - σ) k_compression`` (half the expression of two), and is the model itself
  as ``dv_smooth → 0``;
- the ISO 2631-1 Wk filter (:func:`shockheat.analysis.comfort.wk_state_space`, all 8 states)
  is appended, driven by the body acceleration ``a2``, with quadratures of ``a_w²``, ``F_t²``
  and ``dz²``; its fastest poles (the 100 Hz band limit, 628 rad/s) bound the RK4 step;
- classic RK4 with the road sampled at the step's start, middle and end (a table with half the
  step), rolled out by ``mapaccum`` (a tower of loops of :data:`ROLLOUT_BASE` steps) so the
  expression graph stays one step long. The decisions enter the step itself and ride along as
  constant states, and so do the parameters the drive sets (``constants``: ``sigma_dz``), while
  the vehicle's other parameters are folded in as numbers: the exact Hessian then costs about a
  third of what a full parameter vector per step costs, and one compiled NLP serves every record.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from ..analysis.comfort import WK_F2, wk_state_space
from ..errors import InputError
from .variables import DesignVariable

if TYPE_CHECKING:
    from ..model import QuarterCar

FloatArray = NDArray[np.float64]

#: Names of the quadratures appended after the model's and the filter's states.
QUADRATURES = ("int_aw2", "int_Ft2", "int_dz2")
#: Steps per level of the rollout's tower of loops (``mapaccum``'s ``base``; CasADi's default 10).
#: Measured on the 10.24 s standard problem (5120 steps, compiled): 32 takes a fifth off an IPOPT
#: iteration and a third off building the NLP's derivatives, at about the same compile time.
ROLLOUT_BASE = 32
#: Largest product of the RK4 step and the damper's relaxation rate accepted (stability ends at 2.78).
RK4_STEP_LIMIT = 2.0


def check_rk4_step(step: float, values: Mapping[str, float], variables: Sequence[DesignVariable]) -> None:
    """Refuse an RK4 step ``step`` [s] that the stiffest damper within the bounds of
    ``variables``, or the Wk filter, would make unstable or inaccurate (``values``: the model's
    parameter values [SI], for the masses).

    The damper's fastest mode relaxes at about ``c / μ`` [1/s], c the largest slope and
    ``μ = m1 m2 / (m1 + m2)`` the reduced mass; the Wk band limit has poles at ``2π·100 Hz``.
    Classic RK4 is stable for ``h |λ| < 2.78`` on the real axis; kept below 2.
    """
    mu = values["m1"] * values["m2"] / (values["m1"] + values["m2"])
    rates = {"the Wk band limit at 100 Hz": 2 * math.pi * WK_F2}
    slopes = [v.upper for v in variables if v.velocity_power == 1]
    if slopes:
        rates[f"a damper slope of {max(slopes):.4g} N*s/m"] = max(slopes) / mu
    for what, rate in rates.items():
        if step * rate > RK4_STEP_LIMIT:
            raise InputError(
                f"RK4 step {step} s is too long for {what} (rate {rate:.4g} 1/s); "
                f"use step <= {RK4_STEP_LIMIT / rate:.3g} s",
                key="step",
            )


def road_columns(zr: FloatArray, zr_dot: FloatArray) -> FloatArray:
    """The road of each RK4 step as a column (6 x N): (zr [m], zr_dot [m/s]) at the step's start,
    middle and end, from samples at ``t = i h/2``, ``i = 0 .. 2N``."""
    u = np.vstack([zr, zr_dot])
    return np.vstack([u[:, 0:-1:2], u[:, 1::2], u[:, 2::2]])


@dataclass(frozen=True)
class Metrics:
    """CasADi expressions of one drive's results in terms of the parameter vector.

    ``heat`` [W] mean damper heat flux A(T)/T (eq. 9); ``aw_ms`` [m²/s⁴] mean square of the
    Wk-weighted body acceleration; ``ft_ms`` [N²] mean square dynamic tyre load; ``dz_ms`` [m²]
    mean square suspension travel; ``dz`` [m] the travel at every step end (a row).
    """

    heat: ca.MX
    aw_ms: ca.MX
    ft_ms: ca.MX
    dz_ms: ca.MX
    dz: ca.MX


class AugmentedModel:
    """The quarter car as the design problems integrate it: its rhs with the switch of eq. 3
    blended (``blend_switch``), the ISO 2631-1 Wk filter driven by the body acceleration, and the
    quadratures of ``a_w²``, ``F_t²`` and ``dz²`` (:data:`QUADRATURES`), in that order.

    ``model``: the quarter car (its :meth:`~shockheat.model.quarter_car.QuarterCar.symbolic`
    form); ``blend_switch``: blend ``k_rebound``/``k_compression`` over ``dv_smooth`` [m/s]
    (``False`` runs the model's rhs as it is).
    """

    def __init__(self, model: QuarterCar, blend_switch: bool = True) -> None:
        self.model = model
        self.blend_switch = bool(blend_switch)
        self.symbolic = model.symbolic()
        self.wk = wk_state_space()
        #: Lengths: the model's states, then the filter's, then the quadratures.
        self.n_model = self.symbolic.x.numel()
        self.size = self.n_model + self.wk.order + len(QUADRATURES)

    def state_index(self, name: str) -> int:
        """Index of the model state ``name`` in the augmented state."""
        return [q.name for q in self.symbolic.states].index(name)

    @property
    def quadrature_start(self) -> int:
        """Index of the first quadrature (:data:`QUADRATURES`) in the augmented state."""
        return self.n_model + self.wk.order

    def initial(self, x0: FloatArray) -> FloatArray:
        """The augmented initial state from the model's ``x0`` [SI] (filter at rest, quadratures 0)."""
        return np.concatenate([np.asarray(x0, dtype=float), np.zeros(self.wk.order + len(QUADRATURES))])

    def smoothed_model(self, dv_smooth: float | ca.SX) -> ca.Function:
        """``(x, u, p) -> (xdot, a2, F_t, dz)`` with the switch blended over ``dv_smooth`` [m/s]
        (a number, or a symbol that is then a free variable of the function's expressions)."""
        s = self.symbolic
        out = ca.vertcat(s.rhs, s.output("a2"), s.output("F_t"), s.output("dz"))
        free = [] if isinstance(dv_smooth, (int, float)) else [dv_smooth]
        if not self.blend_switch:
            return ca.Function("smoothed", [s.x, s.u, s.p, *free], [ca.substitute(out, s.t, ca.SX(0))])
        names = [q.name for q in s.parameters]
        i_r, i_c = names.index("k_rebound"), names.index("k_compression")
        sigma = (1 + ca.tanh(s.output("dv") / dv_smooth)) / 2
        k23 = sigma * s.p[i_r] + (1 - sigma) * s.p[i_c]
        # both coefficients set to the blend: the switch of eq. 3 then picks k23 on either side
        blended_p = ca.vertcat(*[k23 if i in (i_r, i_c) else s.p[i] for i in range(s.p.numel())])
        blended = ca.substitute(ca.substitute(out, s.t, ca.SX(0)), s.p, blended_p)
        return ca.Function("smoothed", [s.x, s.u, s.p, *free], [blended])

    def rhs_function(self, dv_smooth: float | ca.SX) -> ca.Function:
        """``(xa, u, p) -> xa_dot`` (and ``dv_smooth`` a fourth input when it is a symbol): the
        augmented rhs at the augmented state ``xa``, road input ``u`` (zr [m], zr_dot [m/s]) and
        model parameters ``p`` [SI]: model, Wk filter states, quadratures."""
        nx, wk = self.n_model, self.wk
        xa = ca.SX.sym("xa", self.size)
        u = ca.SX.sym("u", 2)
        p = ca.SX.sym("p", self.symbolic.p.numel())
        free = [] if isinstance(dv_smooth, (int, float)) else [dv_smooth]
        out = self.smoothed_model(dv_smooth)(xa[:nx], u, p, *free)
        xdot, a2, f_t, dz = out[:nx], out[nx], out[nx + 1], out[nx + 2]
        w = xa[nx : nx + wk.order]
        w_dot = ca.mtimes(ca.DM(wk.A), w) + ca.DM(wk.B) * a2
        aw = ca.mtimes(ca.DM(wk.C), w) + ca.DM(wk.D) * a2
        return ca.Function("augmented", [xa, u, p, *free], [ca.vertcat(xdot, w_dot, aw**2, f_t**2, dz**2)])

    def rk4_step(self, xa: ca.SX, road: ca.SX, p: ca.SX, h: float | ca.SX, dv_smooth: float | ca.SX) -> ca.SX:
        """One classic RK4 step of :meth:`rhs_function` of length ``h`` [s] from ``xa``;
        ``road``: (zr, zr_dot) at the step's start, middle and end (6 values)."""
        f = self.rhs_function(dv_smooth)
        free = [] if isinstance(dv_smooth, (int, float)) else [dv_smooth]
        u0, um, u1 = road[0:2], road[2:4], road[4:6]
        k1 = f(xa, u0, p, *free)
        k2 = f(xa + h / 2 * k1, um, p, *free)
        k3 = f(xa + h / 2 * k2, um, p, *free)
        k4 = f(xa + h * k3, u1, p, *free)
        step: ca.SX = xa + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return step


class ShootingTranscription:
    """RK4 single shooting of ``model`` over a road record.

    Parameters
    ----------
    model: the quarter car (its :meth:`~shockheat.model.quarter_car.QuarterCar.symbolic` form).
    parameters: maps the decision vector (SX, ``n_decisions`` long) and the drive's constants
        (SX, as long as ``constants``) to the model's parameter vector (model order, SI).
    n_decisions: length of the decision vector.
    constants: values of the model parameters that the drive sets (such as ``sigma_dz`` of the
        warm start's run), carried through the rollout beside the decisions so that they are
        inputs of the expressions, not numbers inside them.
    x0: the model's initial state [SI].
    zr, zr_dot: road elevation [m] and velocity [m/s] at ``t = i h/2``, ``i = 0 .. 2N``.
    step: the RK4 step ``h`` [s].
    dv_smooth: velocity [m/s] over which the rebound/compression switch is blended.
    blend_switch: blend the switch of eq. 3 (``k_rebound``/``k_compression``); ``False`` runs the
        model's rhs as it is.
    """

    def __init__(
        self,
        model: QuarterCar,
        x0: FloatArray,
        zr: FloatArray,
        zr_dot: FloatArray,
        step: float,
        dv_smooth: float,
        parameters: Callable[[ca.SX, ca.SX], ca.SX],
        n_decisions: int,
        constants: FloatArray | None = None,
        blend_switch: bool = True,
    ) -> None:
        if zr.size % 2 != 1 or zr.size < 3 or zr.shape != zr_dot.shape:
            raise ValueError("the road record needs 2N + 1 samples at half the RK4 step")
        self.model = model
        self.step = float(step)
        self.n_steps = (zr.size - 1) // 2
        self.duration = self.n_steps * self.step
        self.dv_smooth = float(dv_smooth)
        self._parameters = parameters
        self.n_decisions = int(n_decisions)
        self.constants = np.zeros(0) if constants is None else np.asarray(constants, dtype=float).ravel()
        self.blend_switch = bool(blend_switch)
        self.augmented = AugmentedModel(model, blend_switch)
        self.x0 = self.augmented.initial(x0)
        self.road = road_columns(zr, zr_dot)
        self._rollout = self._build_rollout()

    # ----------------------------------------------------------------- building
    def smoothed_model(self) -> ca.Function:
        """``(x, u, p) -> (xdot, a2, F_t, dz)`` with the switch blended over ``dv_smooth``."""
        return self.augmented.smoothed_model(self.dv_smooth)

    @cached_property
    def step_function(self) -> ca.Function:
        """One RK4 step ``(carried, road) -> carried``: ``carried`` the augmented state (model,
        Wk filter, quadratures) followed by the decisions and the drive's :attr:`constants`,
        ``road`` the (zr, zr_dot) at the step's start, middle and end (a column of :attr:`road`)."""
        n, m = self.x0.size, self.n_decisions
        carried = ca.SX.sym("carried", n + m + self.constants.size)
        xa, decisions = carried[:n], carried[n:]
        road = ca.SX.sym("road", 6)
        p = self._parameters(decisions[:m], decisions[m:])
        x_next = self.augmented.rk4_step(xa, road, p, self.step, self.dv_smooth)
        return ca.Function("rk4", [carried, road], [ca.vertcat(x_next, decisions)])

    def _build_rollout(self) -> ca.Function:
        return self.step_function.mapaccum("rollout", self.n_steps, 1, {"base": ROLLOUT_BASE})

    # ----------------------------------------------------------------- using
    def metrics(
        self, decisions: ca.MX, x0: ca.MX | None = None, road: ca.MX | None = None, constants: ca.MX | None = None
    ) -> Metrics:
        """The drive's metrics as expressions of the decision vector, from the augmented initial
        state ``x0`` over the ``road`` (6 x N, as :attr:`road`) with the drive's ``constants``;
        each defaults to this drive's values, as numbers in the expressions."""
        start = ca.DM(self.x0) if x0 is None else x0
        fixed = ca.DM(self.constants) if constants is None else constants
        road_in = ca.DM(self.road) if road is None else road
        return self.metrics_of(self._rollout(ca.vertcat(start, decisions, fixed), road_in))

    def metrics_of(self, states: ca.MX) -> Metrics:
        """The drive's metrics from augmented states at the ends of steps (columns; the last at the
        record's end): heat and mean squares from the last column, the travel from every column."""
        aug = self.augmented
        final = states[:, -1]
        base = aug.quadrature_start
        T = self.duration
        dz = states[aug.state_index("z2"), :] - states[aug.state_index("z1"), :]
        heat = (final[aug.state_index("A")] - self.x0[aug.state_index("A")]) / T
        return Metrics(heat, final[base] / T, final[base + 1] / T, final[base + 2] / T, dz)
