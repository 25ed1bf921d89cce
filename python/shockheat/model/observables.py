"""What a sensor measures: the measurable channels of the quarter car, as model outputs with
units and a typical sensor noise (the ``y`` and ``sigmay`` of an estimation problem).

Each channel is an output of :meth:`shockheat.model.QuarterCar.symbolic` (``y``), so a
measurement and a simulation compare channel by channel. ``sigma`` is the standard deviation of
a typical sensor's noise [unit of the channel], a default for weighting residuals; ``sensor``
says where the channel comes from on a test vehicle and where the number comes from.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Observable:
    """A measurable channel: output ``name`` [``unit``] with sensor noise ``sigma`` [unit]."""

    name: str
    unit: str
    sigma: float
    sensor: str


#: The measurable channels, in the order an estimation problem lists them.
OBSERVABLES: tuple[Observable, ...] = (
    Observable(
        "a1", "m/s^2", 0.15, "accelerometer on the wheel carrier (unsprung mass); noise of a road-load MEMS sensor"
    ),
    Observable(
        "a2", "m/s^2", 0.03, "accelerometer on the body above the damper (sprung mass); noise of a seismic sensor"
    ),
    Observable("dz", "m", 1e-4, "displacement transducer (LVDT / draw-wire) across the damper; 0.1 mm resolution"),
    Observable("dv", "m/s", 5e-3, "relative velocity across the damper, differentiated from dz; assumed"),
    Observable("F_sh", "N", 4.0, "load cell in the damper's top mount; 4 N noise"),
    Observable("F_t", "N", 20.0, "wheel-force transducer (vertical force at the contact); assumed"),
    Observable("z1", "m", 1e-4, "wheel displacement, integrated or from a laser to the road; assumed like dz"),
    Observable("z2", "m", 1e-4, "body displacement, integrated or from a laser to the road; assumed like dz"),
    Observable("zr", "m", 1e-4, "road profile under the tyre (profilometer); assumed like dz"),
    Observable("T_sh", "K", 0.2, "thermocouple on the damper tube (damper_temperature effect); 0.2 K"),
)


def observable(name: str) -> Observable:
    """The observable channel called ``name``."""
    for o in OBSERVABLES:
        if o.name == name:
            return o
    raise KeyError(f"no observable {name!r}; observables: {', '.join(o.name for o in OBSERVABLES)}")


def observables_of(output_names: list[str] | tuple[str, ...]) -> tuple[Observable, ...]:
    """The observables among a model's ``output_names`` (``T_sh`` only with the thermal effect)."""
    present = set(output_names)
    return tuple(o for o in OBSERVABLES if o.name in present)
