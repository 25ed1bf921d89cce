"""What the caches behind simulate() keep must never change a result: runs through the caches are
bit-identical to a run built from scratch by an independent path (a fresh model object, the road
sampled without the cache, the rest point solved anew, the core called directly)."""

import gc
from importlib import resources

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.engine import CoreRequest, load_core_model, run, shared_model
from shockheat.model import DamperTemperature, QuarterCar
from shockheat.parameters import load_parameter_set
from shockheat.road import cached_time_table, clear_table_cache, polyharmonic_good_asphalt, table_cache
from shockheat.simulation.pass_state import ADAMS_RATE_LIMIT

SHORT = 2.0  # s: long enough for the damper to heat and the road to excite both modes


def _from_scratch(scenario: Scenario) -> dict[str, np.ndarray]:
    """The run of ``scenario`` without any cache of the package: a new QuarterCar object, the road
    table from Road.time_table, the rest point by Newton on this model, the request by hand."""
    pset = load_parameter_set(scenario.vehicle).at_mileage(scenario.mileage_km)
    model = QuarterCar(pset.tyre_reference, pset.damper_shape, [DamperTemperature()])
    p = scenario.parameter_vector(model)
    table = scenario.road.time_table(scenario.speed, scenario.duration, dt=scenario.road_step)
    x0 = model.rest_point(p)
    multistep = "adams" if model.fastest_rate(p) <= ADAMS_RATE_LIMIT else "bdf"  # the rule of multistep="auto"
    x0[:2] += table.zr[0]
    request = CoreRequest(
        p=p, x0=x0, t_out=scenario.output_times(), road_t0=table.t0, road_dt=table.dt, road_zr=table.zr,
        road_zr_dot=table.zr_dot, method=scenario.method, multistep=multistep, rtol=scenario.rtol, atol=scenario.atol,
        fixed_step=scenario.fixed_step, max_steps=scenario.max_steps,
    )  # fmt: skip
    out = run(load_core_model(model), [request])[0]
    return {name: np.asarray(out["y"])[:, j] for j, name in enumerate(model.output_names)}


@pytest.mark.parametrize("method", ["rk4", "cvodes"])
def test_cached_runs_are_bit_identical_to_a_run_from_scratch(method):
    road = polyharmonic_good_asphalt(seed=3)
    scenario = Scenario(vehicle="zastava1100-consistent", speed=20.0, duration=SHORT, road=road, method=method,
                        effects=("damper_temperature",), parameters={"sigma_dz": 0.004})  # fmt: skip
    first, second = simulate(scenario), simulate(scenario)  # the second one entirely from the caches
    reference = _from_scratch(scenario)
    for name, values in reference.items():
        assert np.array_equal(first[name], values), name
        assert np.array_equal(second[name], values), name


def test_a_road_table_is_built_once_per_road_and_grid_and_is_read_only():
    road = polyharmonic_good_asphalt(seed=5)
    table = cached_time_table(road, 10.0, 1.0, dt=1e-3)
    assert cached_time_table(road, 10.0, 1.0, dt=1e-3) is table
    assert cached_time_table(road, 10.0, 1.0 + 1e-4, dt=1e-3) is not table  # one node more
    assert cached_time_table(road, 12.0, 1.0, dt=1e-3) is not table  # another speed
    assert cached_time_table(polyharmonic_good_asphalt(seed=5), 10.0, 1.0, dt=1e-3) is not table  # another object
    fresh = road.time_table(10.0, 1.0, dt=1e-3)  # the uncached path: the same bits
    assert np.array_equal(table.zr, fresh.zr) and np.array_equal(table.zr_dot, fresh.zr_dot)
    with pytest.raises(ValueError):
        table.zr[0] = 1.0  # a cached table cannot be changed under the next caller


def test_the_table_cache_is_bounded_and_forgets_collected_roads(monkeypatch):
    clear_table_cache()
    road = polyharmonic_good_asphalt(seed=6, n_harmonics=8)
    one = cached_time_table(road, 10.0, 1.0, dt=1e-3)
    monkeypatch.setattr(table_cache, "TABLE_CACHE_BYTES", one.zr.nbytes * 2)  # room for one table
    two = cached_time_table(road, 11.0, 1.0, dt=1e-3)
    assert cached_time_table(road, 11.0, 1.0, dt=1e-3) is two
    assert cached_time_table(road, 10.0, 1.0, dt=1e-3) is not one  # evicted, built again
    del road, one, two
    gc.collect()
    assert not table_cache._tables  # the road's tables went with it


def test_a_road_collected_while_the_cache_is_locked_does_not_hang_the_thread():
    """The collector runs a road's finalizer inside whatever allocation triggers it, also one the
    cache makes with its lock held: the finalizer must not wait for that lock."""
    import threading

    clear_table_cache()
    road = polyharmonic_good_asphalt(seed=7, n_harmonics=8)
    cached_time_table(road, 10.0, 1.0, dt=1e-3)

    def collect_inside_the_lock() -> None:
        with table_cache._lock:
            table_cache._forget_road(id(road))  # as the collector would, mid-allocation

    worker = threading.Thread(target=collect_inside_the_lock, daemon=True)
    worker.start()
    worker.join(timeout=10.0)
    assert not worker.is_alive()
    cached_time_table(polyharmonic_good_asphalt(seed=8, n_harmonics=8), 10.0, 1.0, dt=1e-3)  # next access
    assert all(key[0] != id(road) for key in table_cache._tables)  # the noted road's tables dropped there


def test_scenarios_of_one_structure_share_one_model():
    a = Scenario(vehicle="zastava1100-consistent", effects=("damper_temperature",)).model()
    b = Scenario(vehicle="zastava1100-consistent", effects=("damper_temperature",), speed=20.0).model()
    assert a is b
    assert Scenario(vehicle="zastava1100-consistent").model() is not a  # no effect: another structure
    assert Scenario(vehicle="zastava1100-paper", effects=("damper_temperature",)).model() is not a  # tyre

    class Configured(DamperTemperature):
        def __init__(self, table):
            self.table = table  # unhashable: never shared (an id() is reused once an object is collected)

    one = Configured([1.0])
    first = QuarterCar(effects=(one,))
    assert shared_model(first) is first
    assert shared_model(QuarterCar(effects=(one,))) is not first


def test_a_remembered_rest_point_is_a_copy_and_follows_p():
    model = QuarterCar("free_radius", "tanh")
    p = model.default_parameters()
    x0 = model.rest_point(p)
    x0[:] = np.nan  # the caller's copy
    again = model.rest_point(p)
    assert np.all(np.isfinite(again))
    heavier = p.copy()
    heavier[model.parameter_names.index("m2")] *= 1.1
    # a heavier body sits lower: the static spring deflection grows with the load it carries
    assert model.rest_point(heavier)[1] < again[1]


def test_an_edited_parameter_file_is_read_again(tmp_path):
    shipped = resources.files("shockheat.parameters") / "sets" / "zastava1100-consistent.toml"
    original = shipped.read_text(encoding="utf-8")
    assert "\nm2 = 250.0\n" in original  # the line edited below
    path = tmp_path / "car.toml"
    path.write_text(original, encoding="utf-8")
    assert load_parameter_set(path).values["m2"] == 250.0
    assert load_parameter_set(path) is load_parameter_set(path)  # parsed once
    path.write_text(original.replace("\nm2 = 250.0\n", "\nm2 = 321.5\n"), encoding="utf-8")
    assert load_parameter_set(path).values["m2"] == 321.5


def test_a_resolved_parameter_vector_is_a_fresh_copy_that_follows_overrides_speed_and_file(tmp_path):
    """Scenario.resolved() remembers models and vectors; what it returns must be what
    model_parameter_values gives for the scenario (an independent path), whatever ran before."""
    from shockheat.parameters import model_parameter_values

    drive = dict(vehicle="zastava1100-consistent", effects=("damper_temperature",))
    _, model, p = Scenario(**drive, parameters={"c1": 52000.0}).resolved()
    p[:] = 0.0  # the caller's array: the next resolution must not see this
    pset, again, q = Scenario(**drive, parameters={"c1": 52000.0}).resolved()
    assert again is model
    expected = model_parameter_values(model.parameters, pset, {"c1": 52000.0}, {"vehicle_speed": 10.0})
    assert np.array_equal(q, list(expected.values()))
    names = model.parameter_names
    assert Scenario(**drive, parameters={"c1": 53000.0}).resolved()[2][names.index("c1")] == 53000.0
    assert Scenario(**drive, speed=20.0).resolved()[2][names.index("vehicle_speed")] == 20.0
    # a parameter file changed on disk is read again, and its new value used
    shipped = resources.files("shockheat.parameters") / "sets" / "zastava1100-consistent.toml"
    path = tmp_path / "car.toml"
    path.write_text(shipped.read_text())
    before = Scenario(vehicle=str(path)).resolved()[2][names.index("c1")]
    # (another length too: two writes within one tick of the file system's clock share an mtime)
    path.write_text(shipped.read_text().replace("c1 = 50000.0", "c1 = 51234.25"))
    assert (before, Scenario(vehicle=str(path)).resolved()[2][names.index("c1")]) == (50000.0, 51234.25)


def test_a_remembered_vector_never_hides_a_refused_override():
    """True == 1 in Python, but an override True is refused where 1 is taken: the remembered
    vector of one must not answer for the other."""
    from shockheat.errors import ParameterError

    Scenario(parameters={"c1": 50000}).resolved()
    with pytest.raises(ParameterError, match="parameter c1 must be a finite number, got True"):
        Scenario(parameters={"c1": True}).resolved()
