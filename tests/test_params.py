"""The scenario schema: keys declared once, typed and validated, errors that name the key
and where its value came from; resolved scenarios that need nothing else."""

import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from swqa_core.errors import ParameterError
from swqa_core.model.params import DEG
from swqa_core.scenario import load_scenario, scenario_keys, to_yaml
from swqa_core.analysis.docblocks import stale_blocks
from swqa_core.cli.scenario import keys_markdown

ROOT = Path(__file__).resolve().parents[1]


def test_defaults_are_the_papers_aircraft_and_radians_come_once():
    p = load_scenario({}).aircraft
    assert p.mass == 1.6 and p.inertia_y == 0.048
    assert p.wing_area == pytest.approx(1.35 ** 2 / 6)
    cl0, cl1, cd0, cd1, cd2, cm0, cm1 = p.aero.per_radian()
    assert cl1 == pytest.approx(0.0660 / DEG) and cd2 == pytest.approx(0.0004 / DEG ** 2)
    assert cm1 * DEG == pytest.approx(0.0092)


def test_every_key_has_a_type_unit_and_description():
    keys = scenario_keys()
    assert len(keys) > 60
    for key in keys.values():
        assert key.kind in ("float", "int", "bool", "str", "vector"), key.name
        assert key.doc, key.name
        if key.kind in ("float", "vector") and not key.name.startswith(("name", "description")):
            assert key.unit, f"{key.name} has no unit"


@pytest.mark.parametrize("key,value,match", [
    ("aircraft.mass", 0.0, r"aircraft.mass = 0.0 \(--set aircraft.mass=0.0\): must be > 0"),
    ("aircraft.inertia_y", ".nan", "aircraft.inertia_y.*must be finite"),
    ("aircraft.span", "-1.35", "aircraft.span.*must be > 0"),
    ("aircraft.aspect_ratio", "six", "aircraft.aspect_ratio = 'six'.*must be a number"),
    ("path.t_N", "-5", r"path.t_N = -5 \(--set path.t_N=-5\): must be > 0"),
    ("path.trim", "approx", "path.trim = 'approx'.*unknown; valid: small_angle, exact"),
    ("path.N", "0", "path.N = 0.*must be >= 1"),
    ("path.N", "2.5", "path.N = 2.5.*must be an integer"),
    ("design.abar", "guess", "design.abar.*valid: printed, paper, jacobian"),
    ("design.Q0", "[1, 1, 1, 1, 2, 0]", r"design.Q0\[5\] = 0.*must be > 0"),
    ("design.R", "[1]", "design.R.*must have 2 values, has 1"),
    ("filter.enabled", "yes please", "filter.enabled.*must be true or false"),
    ("filter.rho_x", "0", "filter.rho_x"),
    ("disturbance.type", "gust", "disturbance.type = 'gust'.*valid: none, paper, step, sine"),
    ("tracking.altitude_tolerance", "-1", "tracking.altitude_tolerance"),
    ("outcome.altitude_loss_max", "0", r"outcome.altitude_loss_max = 0.*must be > 0"),
    ("outcome.start_height", "-2", "outcome.start_height.*must be > 0"),
    ("aircraft.masss", "1.0", "unknown scenario key aircraft.masss.*did you mean aircraft.mass"),
])
def test_invalid_value_names_the_key_and_its_origin(key, value, match):
    with pytest.raises(ParameterError, match=match):
        load_scenario("S1", sets=[f"{key}={value}"])


@pytest.mark.parametrize("changes,match", [
    ({"simulation.control_rate": 300.0},
     r"whole multiple of simulation.control_rate \(300\) \(.*control_rate from override"),
    ({"actuators.thrust_min": 10.0, "actuators.thrust_max": 5.0}, "thrust_min"),
    ({"design.abar": "paper", "design.check_model": "jacobian"}, "one model"),
    ({"outcome.pitch_min": 100.0, "outcome.pitch_max": 90.0}, "outcome.pitch_min"),
    ({"outcome.level_alpha_min": 12.0}, "outcome.level_alpha_min"),
])
def test_cross_key_checks_name_their_keys(changes, match):
    with pytest.raises(ParameterError, match=match):
        load_scenario("S1", overrides=changes)


def test_errors_in_a_file_give_file_and_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("base: S1\npath:\n  t_N: 5.0\n  speed: 3\n")
    with pytest.raises(ParameterError, match=r"unknown scenario key path.speed \(.*bad.yaml:4\)"):
        load_scenario(path)
    path.write_text("base: S1\nsimulation:\n  control_rate: -1\n")
    with pytest.raises(ParameterError, match=r"simulation.control_rate = -1 \(.*bad.yaml:3\)"):
        load_scenario(path)
    path.write_text("limits: {thrust_min: 0.0}\n")
    with pytest.raises(ParameterError, match="section limits is now actuators"):
        load_scenario(path)
    path.write_text("base: no_such_base\n")
    with pytest.raises(ParameterError, match=r"base \(.*bad.yaml:1\).*no_such_base"):
        load_scenario(path)


def test_base_chains_and_sources():
    s3 = load_scenario("S3")
    assert s3.name == "S3" and not s3.filter.enabled and s3.disturbance.type == "paper"
    assert s3.sources["filter.enabled"].endswith("S3.yaml:5")
    assert s3.sources["disturbance.type"].endswith("S2.yaml:13")
    assert s3.sources["path.t_N"].endswith("S1.yaml:13")
    assert s3.sources["design.aircraft.mass"] == "= aircraft.mass"


def test_design_model_follows_the_aircraft_unless_set():
    heavier = load_scenario("S1", sets=["aircraft.mass=1.76"])
    assert heavier.aircraft.mass == heavier.design.aircraft.mass == 1.76
    wrong = load_scenario("S1", sets=["design.aircraft.mass=1.44"])
    assert wrong.aircraft.mass == 1.6 and wrong.design.aircraft.mass == 1.44
    assert wrong.model().params.mass == 1.6 and wrong.design_model().params.mass == 1.44
    assert wrong.reference_path().model.params.mass == 1.44       # trim on the design model


def test_resolved_yaml_round_trips_and_needs_nothing_else(tmp_path):
    sc = load_scenario("S2", sets=["design.aircraft.mass=1.44", "path.trim=exact"])
    text = to_yaml(sc)
    assert "base:" not in text and "aircraft:" in text
    again = load_scenario(yaml.safe_load(text))
    assert again == sc and to_yaml(again) == text
    path = tmp_path / "copy.yaml"
    path.write_text(text)
    assert load_scenario(path) == sc
    # once resolved, the design model no longer follows the aircraft
    moved = again.with_values({"aircraft.mass": 1.7})
    assert moved.aircraft.mass == 1.7 and moved.design.aircraft.mass == 1.44


def test_with_values_rebuilds_only_the_sections_it_changes():
    """A campaign's flights are with_values of one base: the result equals a scenario
    built whole from its keys, the sections holding no changed key are the base's own
    objects, and a changed section's own check still runs."""
    from swqa_core.scenario.loader import Scenario
    from swqa_core.schema import ConstraintError, build
    base = load_scenario("S2_real")
    flight = base.with_values({"aircraft.mass": 1.7, "wind.dryden.sigma_u": 0.3})
    whole = build(Scenario, flight.flat(), flight.sources)
    assert flight == whole and flight.flat() == whole.flat()
    assert flight.aircraft.mass == 1.7 and flight.wind.dryden.sigma_u == 0.3
    assert flight.path is base.path and flight.outcome is base.outcome
    assert flight.wind is not base.wind and flight.wind.gust is base.wind.gust
    with pytest.raises(ConstraintError, match="outcome.pitch_min"):
        base.with_values({"outcome.pitch_min": base.outcome.pitch_max + 1.0})


def test_check_model_auto_is_resolved():
    assert load_scenario("S1").design.check_model == "jacobian"
    assert load_scenario("S1", sets=["design.abar=paper"]).design.check_model == "paper"


def test_scenario_keys_doc_is_current():
    stale = stale_blocks(ROOT / "docs" / "scenarios.md", {"keys": keys_markdown()})
    assert not stale, "docs/scenarios.md key table is stale: run make docs"


def test_swqa_scenario_show_and_params(tmp_path):
    from swqa_graph.processes import executable
    exe = str(executable("swqa_core", "swqa-scenario"))
    out = subprocess.run([exe, "show", "S2", "--set", "aircraft.mass=1.7", "--sources"],
                         capture_output=True, text=True, check=True).stdout
    assert load_scenario(yaml.safe_load(out)).aircraft.mass == 1.7
    assert "#   aircraft.mass: --set aircraft.mass=1.7" in out
    tool = str(executable("swqa_bringup", "swqa-params"))
    params = yaml.safe_load(subprocess.run([tool, "S2", "--set", "aircraft.mass=1.7"],
                                           capture_output=True, text=True, check=True).stdout)
    p = params["/**"]["ros__parameters"]
    assert p["scenario"] == "" and p["filter"]["enabled"] is True
    assert p["aircraft"]["mass"] == 1.7 and p["design"]["aircraft"]["mass"] == 1.7
    moved = subprocess.run([exe, "params", "S2"], capture_output=True, text=True)
    assert moved.returncode == 2 and "swqa-params" in moved.stderr
    bad = subprocess.run([exe, "show", "S2", "--set", "path.t_N=0"], capture_output=True,
                         text=True)
    assert bad.returncode == 2 and "path.t_N = 0" in bad.stderr and "Traceback" not in bad.stderr


def test_the_former_no_fall_keys_are_read_as_tracking_keys(tmp_path):
    """Bags and files of the former layout store no_fall.*: they read as tracking.*, and
    the origin says so."""
    stored = {"no_fall": {"altitude_tolerance": 0.3, "sink_rate_tolerance": 0.7}}
    sc = load_scenario(stored)
    assert (sc.tracking.altitude_tolerance, sc.tracking.sink_rate_tolerance) == (0.3, 0.7)
    assert "as no_fall.altitude_tolerance" in sc.sources["tracking.altitude_tolerance"]
    file = tmp_path / "old.yaml"
    file.write_text("base: S2\nno_fall:\n  altitude_tolerance: 0.4\n")
    assert load_scenario(file).tracking.altitude_tolerance == 0.4
    with pytest.raises(ParameterError, match=r"tracking.altitude_tolerance = -1.*old.yaml:3"):
        file.write_text("base: S2\nno_fall:\n  altitude_tolerance: -1\n")
        load_scenario(file)
