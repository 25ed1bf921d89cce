"""Parameter estimation: fit model parameters to measurements (``shockheat fit``).

- :mod:`~shockheat.fit.problem`: :class:`FitProblem`, the weighted residual of one or several
  files and its Jacobian from the core's forward sensitivities;
- :mod:`~shockheat.fit.noise`: the noise level of each channel (sidecar, or the data's
  high-frequency floor).
"""

from .noise import NoiseLevel
from .problem import Block, Evaluation, FileSetup, FitProblem

__all__ = ["Block", "Evaluation", "FileSetup", "FitProblem", "NoiseLevel"]
