"""Parameter estimation: fit model parameters to measurements (``shockheat fit``).

- :mod:`~shockheat.fit.problem`: :class:`FitProblem`, the weighted residual of one or several
  files and its Jacobian from the core's forward sensitivities;
- :mod:`~shockheat.fit.noise`: the noise level of each channel (sidecar, or the data's
  high-frequency floor);
- :mod:`~shockheat.fit.estimate`: :func:`estimate` (bounded least squares) and its
  :class:`FitResult`;
- :mod:`~shockheat.fit.covariance`: Fisher information, the HAC widening for autocorrelated
  residuals, correlations and identifiability;
- :mod:`~shockheat.fit.parameter_file`: the fitted vehicle as a parameter set (``fitted.toml``);
  :mod:`~shockheat.fit.report`: the JSON, the table and the overlays; :mod:`~shockheat.fit.command`:
  ``shockheat fit``.
"""

from .covariance import Confidence
from .estimate import FitResult, UnidentifiableWarning, estimate
from .noise import NoiseLevel
from .problem import Block, Evaluation, FileSetup, FitProblem

__all__ = [
    "Block", "Confidence", "Evaluation", "FileSetup", "FitProblem", "FitResult", "NoiseLevel", "UnidentifiableWarning",
    "estimate",
]  # fmt: skip
