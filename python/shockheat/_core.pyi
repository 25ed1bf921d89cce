"""Typed stub of the C++ extension ``shockheat._core`` (sources: cpp/, contract: cpp/README.md)."""

from collections.abc import Mapping, Sequence
from typing import Literal, TypeAlias, TypedDict

import numpy as np
from numpy.typing import ArrayLike, NDArray

# Module-level alias: inside class Model the name `np` is the property (number of parameters).
FloatArray: TypeAlias = NDArray[np.float64]

class SolverError(RuntimeError):
    """The integration failed; the message states the time and the cause.

    ``t`` is the time reached [s] (NaN when no time applies); ``flag`` names the failure: a CVODES
    return flag ("CV_TOO_MUCH_WORK", "CV_CONV_FAILURE", "CV_REPTD_RHSFUNC_ERR", ...) or one of the
    core's own: "nonfinite" (the RK4 state became non-finite), "function_error" (generated code
    returned an error), "out_of_memory", "too_many_roots" (chattering switches),
    "sensitivity_at_root" (forward sensitivities across a discontinuity).
    """

    t: float
    flag: str
    def __init__(self, message: str, t: float = ..., flag: str = "") -> None: ...

class ModelError(RuntimeError):
    """A model library or symbol is missing, or the code does not fulfil the contract."""

class Model:
    """derived(p) and seven step functions, CasADi-generated, + manifest; immutable, shareable
    across threads."""

    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def manifest(self) -> str: ...
    @property
    def nx(self) -> int: ...
    @property
    def nu(self) -> int: ...
    @property
    def np(self) -> int: ...
    @property
    def ny(self) -> int: ...
    @property
    def ng(self) -> int: ...
    @property
    def nd(self) -> int: ...
    @property
    def state_names(self) -> list[str]: ...
    @property
    def parameter_names(self) -> list[str]: ...
    @property
    def output_names(self) -> list[str]: ...
    @property
    def switch_names(self) -> list[str]: ...
    @property
    def input_names(self) -> list[str]: ...
    @property
    def default_inputs(self) -> list[float]: ...
    def evaluate(
        self,
        function: Literal["rhs", "jac_x", "jac_p", "outputs", "out_jac_x", "out_jac_p", "switches"],
        t: float,
        x: Sequence[float],
        u: Sequence[float],
        p: Sequence[float],
    ) -> FloatArray: ...
    def derived(self, p: Sequence[float]) -> list[float]: ...

class Request(TypedDict, total=False):
    p: ArrayLike  # (np,) parameters, SI, manifest order            required
    x0: ArrayLike  # (nx,) state at t0                              required
    t_out: ArrayLike  # (nt,) output times [s], non-decreasing, >= t0 required
    road_dt: float  # road table step [s]                          required
    road_zr: ArrayLike  # (n,) zr at road_t0 + i*road_dt [m]           required
    road_zr_dot: ArrayLike  # (n,) zr_dot at the nodes [m/s]           required
    road_inputs: ArrayLike | None  # (nu - 2, n) command columns on the road nodes; default None: manifest defaults
    road_t0: float  # [s], default 0
    t0: float  # initial time [s], default road_t0
    method: Literal["cvodes", "rk4"]  # default "cvodes"
    multistep: Literal["bdf", "adams"]  # CVODES family, default "bdf"
    rtol: float  # CVODES, default 1e-6
    atol: float | ArrayLike  # CVODES, one value or nx (one per state), default 1e-8
    max_step: float  # CVODES [s], default 0 = unlimited
    initial_step: float  # CVODES [s], default 0 = CVODES's estimate
    max_steps: int | None  # CVODES, cap on the steps of the whole run; default None: per second
    max_steps_per_second: float  # CVODES steps per simulated second [1/s] when max_steps is None, default 20000
    fixed_step: float  # RK4 step [s], default 1e-3
    sens_params: Sequence[int]  # parameter indices for forward sensitivities (CVODES)
    sx0: ArrayLike  # (nx, ns) initial sensitivities, column k = d x0 / d p[sens_params[k]]; default 0

class Result(TypedDict, total=False):
    t: FloatArray  # (nt,)
    x: FloatArray  # (nt, nx)
    y: FloatArray  # (nt, ny)
    sens: FloatArray  # (nt, ny, ns): d y / d p[sens_params[k]], only when requested
    stats: dict[str, int | float]  # steps, rhs_evals, jac_evals, ..., wall_time_s

class RoadTable:
    def __init__(
        self,
        t0: float,
        dt: float,
        zr: Sequence[float],
        zr_dot: Sequence[float],
        commands: Sequence[Sequence[float]] = (),
    ) -> None: ...
    @property
    def n_commands(self) -> int: ...
    @property
    def t0(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def t_end(self) -> float: ...
    def evaluate(self, t: ArrayLike) -> FloatArray:
        """(n, 2 + n_commands) array of [zr, zr_dot, commands]; ValueError outside [t0, t_end]."""

def builtin_model(name: str) -> Model: ...
def builtin_model_names() -> list[str]: ...
def load_model(library_path: str, identifier: str) -> Model: ...
def simulate(model: Model, request: Mapping[str, object] | None = None, **kwargs: object) -> Result: ...
def simulate_batch(model: Model, requests: Sequence[Mapping[str, object]], n_threads: int = 0) -> list[Result]: ...
def sample_harmonics(
    omega: Sequence[float] | FloatArray,
    amplitude: Sequence[float] | FloatArray,
    phase: Sequence[float] | FloatArray,
    anchors: Sequence[float] | FloatArray,
    block: int,
    dx: float,
    n: int,
    threads: int = 0,
) -> tuple[FloatArray, FloatArray]:
    """z = sum_k a_k sin(omega_k x + phi_k) [m] and dz/dx [-] at x_j = x0 + j dx, j < n;
    anchors[a] [m] the position of point a * block. ValueError on inconsistent sizes."""

def parse_number_rows(text: str, start: int, n_columns: int, threads: int = 1) -> FloatArray | None:
    """The rows of ``text[start:]`` as an (n_columns, rows) array, or None where the text is not
    plain rows of ``n_columns`` finite numbers ('\n' between rows, ',' between cells, no blank,
    comment or '\r'; trailing blanks and line ends ignored). Values as Python's float() reads
    the cells, to the bit."""

class DesignKernel:
    """A design kernel's functions ``{prefix}_{name}`` (shockheat.optimize.design_kernel) from
    shared libraries (its first-order part, and its second-order part where given) or built in,
    and their rollout over a road record (the GIL released)."""

    def __init__(self, library_paths: Sequence[str], prefix: str) -> None: ...
    @staticmethod
    def builtin(prefix: str) -> DesignKernel: ...
    @staticmethod
    def builtin_names() -> list[str]: ...
    @property
    def n_states(self) -> int: ...
    @property
    def n_parameters(self) -> int: ...
    @property
    def n_derived(self) -> int: ...
    @property
    def max_second_order(self) -> int: ...
    def rollout(
        self,
        x0: ArrayLike,
        q: ArrayLike,
        road: ArrayLike,
        directions: ArrayLike,
        order: int,
        rows: Sequence[int],
    ) -> tuple[FloatArray, FloatArray]:
        """From x0 over road (n_steps, 6) with parameters q along the rows of directions (m, nq):
        order 0 the states, 1 with first-order, 2 with second-order sensitivities (m <= 3).
        Returns the carried vector at the end (x, the m s_i, the pairs' w_ij) and its entries
        ``rows`` after every step (n_steps, len(rows)). ValueError for a malformed request,
        SolverError at the first non-finite value."""
