"""Aircraft and scenario parameters: typed, validated, errors that name the parameter."""

import math

import pytest
import yaml

from swqa_core.errors import ParameterError
from swqa_core.params import DEG, load_aircraft
from swqa_core.scenario import load_scenario

GOOD = {"mass": 1.6, "inertia_x": 0.058, "inertia_y": 0.048, "inertia_z": 0.052,
        "gravity": 9.81, "air_density": 1.2, "span": 1.35, "aspect_ratio": 6.0,
        "mean_chord": 0.165, "cg_location": 0.1, "aero_center": 0.25,
        "aero": {"CL0": 0.1875, "CL1": 0.066, "CD0": 0.0212, "CD1": 0.0014, "CD2": 0.0004,
                 "CM0": -0.0134, "CM1": 0.0092}}


def write(tmp_path, data):
    path = tmp_path / "aircraft.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_paper_values_and_radian_conversion():
    p = load_aircraft()
    assert p.mass == 1.6 and p.inertia_y == 0.048
    assert p.wing_area == pytest.approx(1.35 ** 2 / 6)
    assert p.aero.CL1 == pytest.approx(0.0660 / DEG)
    assert p.aero.CD2 == pytest.approx(0.0004 / DEG ** 2)
    assert p.aero.CM1 * DEG == pytest.approx(0.0092)


@pytest.mark.parametrize("key,value,match", [
    ("mass", 0.0, "mass.*positive"),
    ("mass", -1.0, "mass.*positive"),
    ("inertia_y", float("nan"), "inertia_y.*finite"),
    ("air_density", 0.0, "air_density.*positive"),
    ("span", -1.35, "span.*positive"),
    ("aspect_ratio", "six", "aspect_ratio.*number"),
    ("cg_location", float("inf"), "cg_location.*finite"),
])
def test_invalid_value_names_parameter_and_file(tmp_path, key, value, match):
    data = dict(GOOD, **{key: value})
    path = write(tmp_path, data)
    with pytest.raises(ParameterError, match=match) as err:
        load_aircraft(path)
    assert str(path) in str(err.value)


def test_missing_and_unknown_keys(tmp_path):
    data = {k: v for k, v in GOOD.items() if k != "gravity"}
    with pytest.raises(ParameterError, match="missing parameter gravity"):
        load_aircraft(write(tmp_path, data))
    with pytest.raises(ParameterError, match="unknown parameter masss"):
        load_aircraft(write(tmp_path, dict(GOOD, masss=1.0)))
    bad_aero = dict(GOOD, aero={**GOOD["aero"], "CL2": 1.0})
    with pytest.raises(ParameterError, match="aero.CL2"):
        load_aircraft(write(tmp_path, bad_aero))
    nan_aero = dict(GOOD, aero={**GOOD["aero"], "CD0": math.nan})
    with pytest.raises(ParameterError, match="aero.CD0.*finite"):
        load_aircraft(write(tmp_path, nan_aero))


@pytest.mark.parametrize("section,values,match", [
    ("path", {"t_N": -5.0}, "path.t_N"),
    ("path", {"trim": "approx"}, "path.trim.*valid: small_angle, exact"),
    ("path", {"N": 0}, "path.N"),
    ("design", {"abar": "guess"}, "design.abar.*valid"),
    ("design", {"Q0": [1, 1, 1, 1, 2, 0]}, r"design.Q0\[5\]"),
    ("design", {"abar": "paper", "check_model": "jacobian"}, "one model"),
    ("filter", {"rho_x": 0.0}, "filter.rho_x"),
    ("disturbance", {"type": "gust"}, "disturbance.type"),
    ("simulation", {"plant_rate": 1000.0, "control_rate": 300.0}, "whole multiple"),
    ("limits", {"thrust_min": 10.0, "thrust_max": 5.0}, "thrust_min"),
    ("no_fall", {"altitude_tolerance": -1.0}, "no_fall.altitude_tolerance"),
])
def test_invalid_scenario_parameter_is_named(section, values, match):
    with pytest.raises(ParameterError, match=match):
        load_scenario("S1", {section: values})


def test_unknown_scenario_section_and_key(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\npath: {t_N: 5.0, speed: 3}\n")
    with pytest.raises(ParameterError, match="path.speed.*bad.yaml"):
        load_scenario(path)
    path.write_text("name: bad\nwind: {}\n")
    with pytest.raises(ParameterError, match="wind"):
        load_scenario(path)


def test_user_scenario_without_code(tmp_path):
    """A new disturbance profile and other rates through YAML alone."""
    path = tmp_path / "gusty.yaml"
    path.write_text(yaml.safe_dump({
        "name": "gusty", "filter": {"enabled": True},
        "disturbance": {"type": "step", "amplitude": [0.0, -1.0], "start": 2.0},
        "simulation": {"plant_rate": 2000.0, "control_rate": 400.0, "duration": 5.0}}))
    sc = load_scenario(path)
    d = sc.disturbance()
    assert d(1.9) == (0.0, 0.0) and d(2.0) == (0.0, -1.0)
    assert sc.simulation.substeps == 5 and sc.simulation.control_steps == 2000
