"""Static compression of the free-radius tyre: Newton's method on the tyre cubic from an upper
bound of the root converges for any term that dominates the cubic (elements.static_tyre_compression).

The expected value is the defining property, ``c3 δ0 + c4 δ0**2 + c5 δ0**3 = load``, checked here
for tyres dominated by each term in turn (the bound of that term is then the tightest start).
"""

import pytest
from shockheat.model import elements

LOAD = 277.5 * 9.80665  # N, the quarter car's static load (Table 1 masses)


@pytest.mark.parametrize(
    ("c3", "c4", "c5"),
    [(5000.0, 5e5, 5e5), (8e4, 0.0, 0.0), (1.0, 6e5, 0.0), (1.0, 0.0, 9e6), (1.0, 1e3, 9e6), (1e3, 1.0, 1e3)],
    ids=["table1", "linear", "quadratic", "cubic", "cubic-with-small-quadratic", "weak"],
)
def test_static_compression_carries_the_load(c3, c4, c5):
    delta0 = float(elements.static_tyre_compression(LOAD, c3, c4, c5))
    assert delta0 > 0
    assert c3 * delta0 + c4 * delta0**2 + c5 * delta0**3 == pytest.approx(LOAD, rel=1e-10)
