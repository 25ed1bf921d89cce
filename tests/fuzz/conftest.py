"""Hypothesis budgets of the parser fuzz tests, chosen by ``HYPOTHESIS_PROFILE``.

``default`` (``make test``): a few seconds per parser. ``fuzz`` (``make fuzz``): a long search.
``ci``: the default budget, derandomised (the same examples every run).
Every profile has a deadline: a parser that hangs on an input fails the property.
"""

import os

from hypothesis import HealthCheck, settings

_COMMON = {"suppress_health_check": [HealthCheck.too_slow, HealthCheck.filter_too_much], "print_blob": True}
settings.register_profile("default", max_examples=60, deadline=2000, **_COMMON)
settings.register_profile("ci", max_examples=60, deadline=2000, derandomize=True, **_COMMON)
settings.register_profile("fuzz", max_examples=3000, deadline=5000, **_COMMON)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
