"""The one road-name grammar: every name parses to one road, the same for every command."""

import math

import numpy as np
import pytest
import scipy.fft
from shockheat.errors import InputError
from shockheat.road import (
    FlatRoad,
    HarmonicRoad,
    MeasuredExcitation,
    MeasuredProfile,
    PeriodicHarmonicRoad,
    TimeDefinedRoad,
    iso8608_psd,
    parse_road_name,
    road_from_name,
)


@pytest.mark.parametrize(
    ("text", "kind", "road_class", "waviness", "reference"),
    [
        ("flat", "flat", "A", 2.0, 10.0),
        ("Good-Asphalt", "good-asphalt", "A", 2.0, 10.0),
        ("iso-b", "iso", "B", 2.0, 10.0),
        ("iso-A-w0", "iso", "A", 0.0, 10.0),
        ("iso-H-w1.5", "iso", "H", 1.5, 10.0),
        ("time-iso-A", "time", "A", 2.0, 10.0),
        ("time@35-iso-C-w0", "time", "C", 0.0, 35.0),
    ],
)
def test_names_parse(text, kind, road_class, waviness, reference):
    name = parse_road_name(text)
    assert (name.kind, name.road_class, name.waviness, name.reference_speed) == (kind, road_class, waviness, reference)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("iso-Z", "unknown ISO 8608 class 'Z'"),
        ("iso-A-x3", "unknown suffix 'x3'"),
        ("iso-A-wfast", "cannot read the waviness"),
        ("time@-iso-A", "cannot read the reference speed"),
        ("time@0-iso-A", "reference speed must be > 0"),
        ("time-flat", "wraps an ISO road"),
        ("timely-iso-A", "unknown road"),
        ("cobblestones", "unknown road 'cobblestones'; use flat, good-asphalt, iso-A..iso-H"),
        ("", "a road is a name or a CSV path"),
    ],
)
def test_bad_names_say_what_is_known(text, message):
    with pytest.raises(InputError, match=message) as err:
        parse_road_name(text)
    assert err.value.key == "road"


def test_a_file_that_is_not_a_csv_is_refused_by_name(tmp_path):
    sidecar = tmp_path / "run.json"
    sidecar.write_text("{}")
    with pytest.raises(InputError, match="a road file is a CSV named"):
        parse_road_name(str(sidecar))


def test_each_name_builds_its_road():
    assert isinstance(road_from_name("flat", 10.0, 5.0), FlatRoad)
    good = road_from_name("good-asphalt", 10.0, 5.0, seed=2)
    assert isinstance(good, HarmonicRoad) and good.spatial_frequencies.size == 400
    timed = road_from_name("time@35-iso-A", 10.0, 5.0)
    assert isinstance(timed, TimeDefinedRoad) and timed.reference_speed == 35.0
    # w = 0 is white in space: the target PSD is the class level at every n.
    white = road_from_name("iso-C-w0", 10.0, 5.0)
    n = np.array([0.05, 0.5, 2.0])
    np.testing.assert_allclose(white.psd(n), iso8608_psd(0.1, "C", 2.0) * np.ones(3))


def test_the_periodic_road_repeats_just_after_the_distance_the_run_drives():
    speed, duration, step = 20.0, 7.3, 1e-3
    road = road_from_name("iso-A", speed, duration, step, seed=4)
    assert isinstance(road, PeriodicHarmonicRoad)
    points = scipy.fft.next_fast_len(math.ceil(duration / step) + 2)
    assert road.length == pytest.approx(points * speed * step)  # the module docstring's rule
    assert road.length > speed * duration
    assert f"repeats every {road.length:.6g} m" in road.describe()
    x = np.linspace(0.0, 3.0, 7)
    np.testing.assert_allclose(road.elevation(x + road.length), road.elevation(x), atol=1e-12)


def test_the_same_name_and_arguments_give_the_same_road_bit_for_bit():
    a = road_from_name("iso-B-w1", 35.0, 4.0, seed=9).time_table(35.0, 4.0)
    b = road_from_name("iso-B-w1", 35.0, 4.0, seed=9).time_table(35.0, 4.0)
    np.testing.assert_array_equal(a.zr, b.zr)


def test_a_csv_path_is_a_profile_or_a_sampled_excitation_by_its_header(tmp_path):
    profile = tmp_path / "profile.csv"
    profile.write_text("x [m], z [mm]\n" + "".join(f"{0.1 * i}, {math.sin(i)}\n" for i in range(50)))
    road = road_from_name(str(profile), 10.0, 1.0)
    assert isinstance(road, MeasuredProfile) and "not periodic" in road.describe()
    record = tmp_path / "record.csv"
    record.write_text("t [s],zr [mm]\n" + "".join(f"{0.005 * i},{math.sin(0.1 * i)}\n" for i in range(400)))
    road = road_from_name(str(record), 10.0, 1.0)
    assert isinstance(road, MeasuredExcitation) and road.zr[5] == pytest.approx(1e-3 * math.sin(0.5))
    assert "not periodic" in road.describe()
