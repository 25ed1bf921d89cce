"""Compare the model with a measured file and locate where it fails.

- :mod:`~shockheat.compare.experiment`: measurement -> experiment (kind, inputs, compared and
  auxiliary channels, uniform sampling);
- :mod:`~shockheat.compare.prediction`: the model's run on the measured inputs (quarter car or
  damper dyno), modal frequencies, settling window;
- :mod:`~shockheat.compare.metrics`: fit metrics, noise levels, effective sample sizes;
- :mod:`~shockheat.compare.locate_time`, :mod:`~shockheat.compare.locate_dependence`: the
  failure-location views (windows, bands, whiteness, auxiliary channels, state bins);
- :mod:`~shockheat.compare.comparison`: :func:`compare`; :mod:`~shockheat.compare.report`: JSON
  and summary; :mod:`~shockheat.compare.figures`: one PNG per view;
- :mod:`~shockheat.compare.verdict`: the comparison in plain words;
  :mod:`~shockheat.compare.html_report`: :func:`write_html_report`, the self-contained HTML page.
"""

from .comparison import Comparison, compare
from .experiment import KINDS, Experiment, load_experiment
from .html_report import comparison_report, write_html_report
from .report import summary_table, write_json

__all__ = [
    "KINDS",
    "Comparison",
    "Experiment",
    "compare",
    "comparison_report",
    "load_experiment",
    "summary_table",
    "write_html_report",
    "write_json",
]
