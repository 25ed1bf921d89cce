"""Diagnosis: which physical effect the model lacks, found from measurements.

- :func:`diagnose` (:mod:`~shockheat.diagnosis.diagnose`): baseline fit, failure location, a
  score screen of every registered effect, refits, acceptance on held-out data, a verdict;
- :mod:`~shockheat.diagnosis.synth`: synthetic records with hidden effects to test it on;
- :mod:`~shockheat.diagnosis.selection` and :mod:`~shockheat.diagnosis.score`: the statistics.
"""

from .diagnose import DEFAULT_FREE, Diagnosis, diagnose
from .synth import Truth, synthesize, write_synthetic

__all__ = ["DEFAULT_FREE", "Diagnosis", "Truth", "diagnose", "synthesize", "write_synthetic"]
