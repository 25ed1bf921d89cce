"""What evaluates a damper design's NLP: the core's rollout of the design kernel, or CasADi.

Both pose the same NLP (:func:`~.nlp.design_problem`, :func:`~.nlp.least_problem`) on the drive's
squared metrics and give IPOPT the exact Hessian of its Lagrangian from forward sensitivities:

- :class:`KernelEngine` (``engine="kernel"``, the default): the squares are a
  :class:`~.kernel_nlp.SquaresFunction` of the decisions, evaluated by the core's loop over the
  design kernel (:mod:`.design_kernel`), compiled once per model structure, so a new problem
  (another vehicle, record, length, set of decisions, limits) compiles nothing
  (``benchmarks/bench_optimize.py`` times both engines).
- :class:`CasadiEngine` (``engine="casadi"``): the squares are CasADi expressions through the
  whole rollout (:class:`~.transcription.ShootingTranscription`), run in CasADi's virtual machine
  or compiled to C once per problem shape (:mod:`.compiled_nlp`). It is the kernel's independent
  reference in the tests, and the fallback where the kernel cannot be compiled or an exact
  Hessian is asked for more decisions than the kernel carries
  (:data:`~.design_kernel.SECOND_ORDER_DIRECTIONS`).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from functools import cached_property
from typing import Any, Protocol

import casadi as ca
import numpy as np

from .. import Scenario
from . import compiled_nlp
from .design_kernel import SECOND_ORDER_DIRECTIONS, DesignKernel, KernelUnavailable
from .kernel_nlp import KernelDrive, SquaresFunction, SquaresHessian
from .lagrangian_hessian import HESSIAN_TAG, hessian_function, lagrangian_hessian, lagrangian_weights
from .nlp import Nlp, squares_from_vector
from .solver_options import JIT_STEPS, ipopt_options
from .transcription import AugmentedModel, Metrics, ShootingTranscription, road_columns
from .variables import DesignVariable

__all__ = ["CasadiEngine", "Engine", "KernelEngine", "engine_for"]

Build = Callable[[Nlp], Mapping[str, ca.MX]]


class DamperDesign(Protocol):
    """What an engine asks of a design (:class:`~.problem.DamperDesign`): its drive, decisions,
    options, and the model's pieces it derives from them."""

    @property
    def scenario(self) -> Scenario: ...
    @property
    def design_variables(self) -> tuple[DesignVariable, ...]: ...
    @property
    def step(self) -> float: ...
    @property
    def dv_smooth(self) -> float: ...
    @property
    def max_iterations(self) -> int: ...
    @property
    def tolerance(self) -> float: ...
    @property
    def engine(self) -> str: ...
    @property
    def jit(self) -> bool | None: ...
    @property
    def base_point(self) -> tuple[np.ndarray, np.ndarray]: ...
    @property
    def shooting(self) -> ShootingTranscription: ...
    def hessian_method(self) -> str: ...
    def v_scale(self) -> float: ...
    def static_load(self) -> float: ...
    def road(self) -> tuple[np.ndarray, np.ndarray]: ...
    def augmented_model(self) -> AugmentedModel: ...
    def squares_of(self, metrics: Metrics) -> dict[str, ca.MX]: ...


def _nlp_of(design: DamperDesign, theta: ca.MX, record: ca.MX, values: np.ndarray, squares: dict[str, ca.MX]) -> Nlp:
    """The NLP's pieces around the squares' expressions ``squares`` of ``theta`` and ``record``."""
    p0, names, v_scale = design.base_point[0], design.scenario.model().parameter_names, design.v_scale()
    variables = design.design_variables
    return Nlp(
        theta=theta,
        theta0=np.array([var.to_si(p0[names.index(var.name)], v_scale) / var.scale for var in variables]),
        lower=np.array([var.lower / var.scale for var in variables]),
        upper=np.array([var.upper / var.scale for var in variables]),
        record=record,
        record_values=values,
        squares=squares,
        evaluate=ca.Function("evaluate", [theta, record], [ca.mmax(e) for e in squares.values()]),
    )


class Engine:
    """An engine of a design: its NLP's pieces (:attr:`nlp`) and IPOPT's solvers of NLPs built on
    them (:meth:`solver`)."""

    name = ""

    def __init__(self, design: DamperDesign) -> None:
        self.design = design

    @property
    def exact(self) -> bool:
        return self.design.hessian_method() == "exact"

    def options(self) -> dict[str, Any]:
        return ipopt_options(self.design.max_iterations, self.design.tolerance, self.exact)

    @cached_property
    def nlp(self) -> Nlp:
        raise NotImplementedError

    def solver(self, name: str, build: Build, functions: tuple[ca.Function, ...] = ()) -> compiled_nlp.CompiledNlp:
        raise NotImplementedError


class KernelEngine(Engine):
    """The NLP on the core's rollout of the design kernel (module docstring)."""

    name = "kernel"

    @cached_property
    def drive(self) -> KernelDrive:
        """The drive as the kernel rolls it out: ``q = (p0; step; dv_smooth)`` with the decisions'
        entries along their directions (the map of :meth:`DamperDesign.parameter_expression`).
        Compiles the kernel when it is not in the cache (:class:`KernelUnavailable` where it
        cannot)."""
        design = self.design
        p0, x0 = design.base_point
        names = design.scenario.model().parameter_names
        augmented = design.augmented_model()
        q_base = np.concatenate([p0, [design.step, design.dv_smooth]])
        directions = np.zeros((len(design.design_variables), q_base.size))
        for i, var in enumerate(design.design_variables):
            j = names.index(var.name)
            directions[i, j] = var.to_model(1.0, design.v_scale()) * var.scale
            q_base[j] = 0.0
        road = np.ascontiguousarray(road_columns(*design.road()).T)
        return KernelDrive(
            DesignKernel(augmented).core(second_order=self.exact), augmented, augmented.initial(x0), q_base, directions, road,
            design.scenario.duration, design.static_load(),
        )  # fmt: skip

    @cached_property
    def functions(self) -> tuple[SquaresFunction, SquaresHessian]:
        """The squares and their weighted Hessian as CasADi functions (kept here: CasADi holds no
        reference to a Python callback). With the exact Hessian the squares' Jacobian comes from
        the second-order rollout, which the Hessian at the same point then reuses."""
        return SquaresFunction(self.drive, 2 if self.exact else 1), SquaresHessian(self.drive)

    @cached_property
    def nlp(self) -> Nlp:
        theta = ca.MX.sym("theta", len(self.design.design_variables))
        squares = squares_from_vector(self.functions[0](theta))
        return _nlp_of(self.design, theta, ca.MX.sym("record", 0), np.zeros(0), squares)

    def solver(self, name: str, build: Build, functions: tuple[ca.Function, ...] = ()) -> compiled_nlp.CompiledNlp:
        """IPOPT on ``build(nlp)`` in CasADi's virtual machine around the kernel's functions."""
        options = self.options()
        lagrangian = lagrangian_weights(self.nlp, build, self.drive.n_squares) if self.exact else None
        if lagrangian is not None:
            options["hess_lag"] = hessian_function(lagrangian, self.functions[1](self.nlp.theta, lagrangian.weights))
        elif self.exact:  # not affine in the squares: no Hessian from the kernel
            options = ipopt_options(self.design.max_iterations, self.design.tolerance, False)
        problem: dict[str, Any] = dict(build(self.nlp))
        return compiled_nlp.CompiledNlp(ca.nlpsol(name, "ipopt", problem, options), {}, False)


class CasadiEngine(Engine):
    """The NLP as CasADi expressions through the rollout (module docstring)."""

    name = "casadi"

    @property
    def compile_c(self) -> bool:
        """Whether the NLP's functions are compiled to C: the design's ``jit``, or by the record's
        length (:data:`~.solver_options.JIT_STEPS`)."""
        design = self.design
        steps = round(design.scenario.duration / design.step)
        return bool(design.jit) if design.jit is not None else steps >= JIT_STEPS

    @cached_property
    def nlp(self) -> Nlp:
        shooting = self.design.shooting
        theta = ca.MX.sym("theta", len(self.design.design_variables))
        start = ca.MX.sym("x0", shooting.x0.size)
        constants = ca.MX.sym("constants", shooting.constants.size)
        road = ca.MX.sym("road", *shooting.road.shape)
        squares = self.design.squares_of(shooting.metrics(theta, start, road, constants))
        record = ca.vertcat(start, constants, ca.vec(road))
        values = np.concatenate([shooting.x0, shooting.constants, shooting.road.ravel(order="F")])
        return _nlp_of(self.design, theta, record, values, squares)

    def solver(self, name: str, build: Build, functions: tuple[ca.Function, ...] = ()) -> compiled_nlp.CompiledNlp:
        """IPOPT on ``build(nlp)``, compiled when :attr:`compile_c`; the exact Hessian, where it is
        used, by forward sensitivities (:mod:`.lagrangian_hessian`: a third of the time of
        CasADi's AD through the rollout, a fifth of the time to build)."""
        design = self.design
        squares_of = lambda states: design.squares_of(design.shooting.metrics_of(states))  # noqa: E731
        forward = lambda: lagrangian_hessian(self.nlp, design.shooting, squares_of, build)  # noqa: E731
        hessian = compiled_nlp.LazyHessian(forward, HESSIAN_TAG) if self.exact else None
        return compiled_nlp.solver(name, build(self.nlp), self.options(), functions, self.compile_c, hessian)


def engine_for(design: DamperDesign) -> Engine:
    """The engine that runs ``design``: its ``engine``, or the casadi engine where the kernel
    cannot serve (module docstring), with a :class:`~.compiled_nlp.CompilationWarning` when the
    kernel could not be compiled."""
    too_many = design.hessian_method() == "exact" and len(design.design_variables) > max(SECOND_ORDER_DIRECTIONS)
    if design.engine == "casadi" or too_many:
        return CasadiEngine(design)
    engine = KernelEngine(design)
    try:
        engine.drive  # noqa: B018 - compile (or find) the kernel now
    except KernelUnavailable as err:
        warnings.warn(
            f"the design kernel could not be compiled ({err}); the design NLP runs on the casadi engine",
            compiled_nlp.CompilationWarning,
            stacklevel=4,
        )
        return CasadiEngine(design)
    return engine
