"""Command signals and the command columns of a request, without the compiled core.

Every expected number is the signal's own value at a node (linear interpolation of a straight
line is exact) or a declared default of the effect.
"""

import numpy as np
import pytest
from shockheat import Scenario
from shockheat.engine import command_columns, command_signal
from shockheat.errors import InputError
from shockheat.model import QuarterCar, effect_by_name
from shockheat.model.damper_dyno import DamperDyno
from shockheat.model.effects import Effect, SemiActiveDamper

DEFAULT_CURRENT = SemiActiveDamper.inputs[0].default


def _semi_active_car() -> QuarterCar:
    return QuarterCar(effects=[effect_by_name("semi_active_damper")])


def test_the_inputs_of_a_model_are_the_road_then_the_effects_commands():
    car, dyno = _semi_active_car(), DamperDyno(effects=[effect_by_name("semi_active_damper")])
    assert [q.name for q in car.inputs] == ["zr", "zr_dot", "I_valve"]
    assert [q.name for q in dyno.inputs] == ["dz", "dv", "I_valve"]
    assert car.symbolic().u.shape[0] == 3 and dyno.symbolic().u.shape[0] == 3
    assert "I_valve" in car.output_names and "I_valve" in dyno.output_names  # the command is a channel too
    assert [q.name for q in QuarterCar().inputs] == ["zr", "zr_dot"]  # no effect input: u as before
    assert list(car.default_inputs()) == [0.0, 0.0, DEFAULT_CURRENT]


def test_columns_interpolate_the_signal_linearly_onto_the_nodes():
    car = _semi_active_car()
    t, values = np.array([0.0, 1.0, 2.0]), np.array([0.2, 1.2, 0.7])
    signal = command_signal("I_valve", (t, values))
    columns = command_columns(car, {"I_valve": signal}, 0.0, 0.25, 9, (0.0, 2.0))
    assert columns is not None and columns.shape == (1, 9)
    nodes = 0.25 * np.arange(9)
    np.testing.assert_array_equal(columns[0], np.interp(nodes, t, values))
    assert columns[0][4] == 1.2  # a node on a sample takes the sample


def test_no_signal_means_no_column_and_the_declared_default():
    car = _semi_active_car()
    assert command_columns(car, {}, 0.0, 0.1, 5, (0.0, 0.4)) is None  # the core uses the manifest defaults
    assert command_columns(QuarterCar(), {}, 0.0, 0.1, 5, (0.0, 0.4)) is None  # a model without inputs


def test_a_model_with_two_command_inputs_keeps_the_default_of_the_one_without_signal():
    from shockheat.model.quantities import Quantity

    class SecondCommand(Effect):  # not registered: an effect that only declares a second input
        name = "second_command_for_test"
        inputs = (Quantity("Y_cmd", "V", "a second command", 2.5, 0.0, 10.0),)

    car = QuarterCar(effects=[effect_by_name("semi_active_damper"), SecondCommand()])
    columns = command_columns(car, {"Y_cmd": command_signal("Y_cmd", ([0.0, 1.0], [1.0, 3.0]))}, 0.0, 0.5, 3, (0, 1))
    assert columns is not None
    np.testing.assert_array_equal(columns[0], DEFAULT_CURRENT)
    np.testing.assert_array_equal(columns[1], [1.0, 2.0, 3.0])


@pytest.mark.parametrize(
    ("t", "values", "message"),
    [
        ([0.0, 1.0, 2.0], [0.1, np.nan, 0.3], "value of sample 1 is not finite"),
        ([0.0, np.inf], [0.1, 0.2], "time of sample 1 is not finite"),
        ([0.0], [0.1], "1 sample"),
        ([0.0, 1.0, 1.0], [0.1, 0.2, 0.3], "increase strictly; sample 2"),
        ([0.0, 2.0, 1.0], [0.1, 0.2, 0.3], "increase strictly; sample 2"),
        ([0.0, 1.0], [0.1, 0.2, 0.3], "1-D of one length"),
    ],
)
def test_a_bad_signal_is_refused_by_name(t, values, message):
    with pytest.raises(InputError, match=message) as caught:
        Scenario(effects=("semi_active_damper",), signals={"I_valve": (t, values)})
    assert caught.value.key == "I_valve"


def test_a_signal_of_text_is_refused():
    with pytest.raises(InputError, match="numbers"):
        command_signal("I_valve", (["a", "b"], [0.1, 0.2]))
    with pytest.raises(InputError, match="pair"):
        command_signal("I_valve", 3.0)  # type: ignore[arg-type]


def test_a_signal_shorter_than_the_run_is_refused():
    car = _semi_active_car()
    signal = command_signal("I_valve", ([0.0, 1.0], [0.2, 0.4]))
    with pytest.raises(InputError, match=r"covers \[0, 1\] s but the run needs \[0, 2\] s"):
        command_columns(car, {"I_valve": signal}, 0.0, 0.5, 5, (0.0, 2.0))


def test_a_signal_outside_the_declared_range_is_refused():
    car = _semi_active_car()
    upper = SemiActiveDamper.inputs[0].upper
    signal = command_signal("I_valve", ([0.0, 1.0, 2.0], [0.2, upper + 1.0, 0.4]))
    with pytest.raises(InputError, match="at t = 1 s is outside its range"):
        command_columns(car, {"I_valve": signal}, 0.0, 0.5, 5, (0.0, 2.0))


def test_a_signal_file_in_the_wrong_unit_is_refused(tmp_path):
    path = tmp_path / "valve.csv"
    path.write_text("t [s],I_valve [V]\n0,0.1\n1,0.2\n2,0.3\n")
    signal = command_signal("I_valve", path)
    with pytest.raises(InputError, match="is in V; the input is in A") as caught:
        command_columns(_semi_active_car(), {"I_valve": signal}, 0.0, 0.5, 5, (0.0, 2.0))
    assert caught.value.source == str(path)


def test_a_signal_file_in_milliampere_is_converted(tmp_path):
    path = tmp_path / "valve.csv"
    path.write_text("t [s],I_valve [mA]\n0,100\n1,300\n")
    columns = command_columns(_semi_active_car(), {"I_valve": command_signal("I_valve", path)}, 0, 0.5, 3, (0, 1))
    assert columns is not None
    np.testing.assert_allclose(columns[0], [0.1, 0.2, 0.3], rtol=1e-15)


def test_a_signal_file_without_the_channel_is_refused(tmp_path):
    path = tmp_path / "valve.csv"
    path.write_text("t [s],Y [V]\n0,0.1\n1,0.2\n")
    with pytest.raises(InputError, match="no channel 'I_valve'"):
        command_signal("I_valve", path)


def test_a_signal_no_effect_reads_is_refused():
    signal = command_signal("I_valve", ([0.0, 1.0], [0.2, 0.4]))
    with pytest.raises(InputError, match="no effect of the model reads a signal 'I_valve'"):
        command_columns(QuarterCar(), {"I_valve": signal}, 0.0, 0.5, 3, (0.0, 1.0))
