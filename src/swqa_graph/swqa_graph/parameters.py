"""Scenario parameters as declared ROS parameters.

Each node declares ``scenario`` (a name under config/scenarios/ or a YAML path) and then
every leaf of the scenario sections it uses as ``<section>.<key>``, with the scenario
file's value as default and a descriptor. Values given with ``--ros-args -p`` or a
``--params-file`` override the file; the merged scenario is validated by swqa_core, whose
ParameterError names the offending parameter. Parameters are read-only once running.
"""

import math
from dataclasses import asdict

import yaml
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult

from swqa_core.errors import ParameterError
from swqa_core.scenario import load_scenario

__all__ = ["declare_scenario", "declare", "freeze_parameters"]

_DESCRIPTIONS = {
    "scenario": "scenario name under config/scenarios/ (S1, S2, S3, ...) or a YAML file path",
    "path.t_N": "[s] transition time of the path (V.1)",
    "path.V0": "[m/s] initial reference speed",
    "path.VN": "[m/s] final reference speed",
    "path.N": "[-] number of sub-intervals of the partition t_k",
    "path.partition_exponent": "[-] e in t_k = t_N (k/N)^e (paper: 475/1918)",
    "path.trim": "trim solution: small_angle (II.8) or exact (II.6)",
    "path.pitch_rate": "reference pitch rate: paper (dGamma/dt) or exact (d(Gamma+alpha)/dt)",
    "simulation.plant_rate": "[Hz] RK4 integration rate of the plant",
    "simulation.control_rate": "[Hz] control rate; the plant holds each command one period",
    "simulation.duration": "[s] flight time",
    "design.abar": "A-bar of the LQ design: printed (V.2), paper or jacobian",
    "design.check_model": "model of the stability check (IV.4): paper or jacobian",
    "design.j": "[-] index j of A-bar = A_qj",
    "design.Q0": "diagonal of Q0 (6 values) of the Riccati equation (IV.3)",
    "design.R": "diagonal of R (2 values) of the Riccati equation (IV.3)",
    "filter.enabled": "Beard-Jones disturbance rejection (IV.7) on or off",
    "filter.rho_x": "[rad/s] double pole of the x^ subsystem",
    "filter.rho_z": "[rad/s] double pole of the z^-theta subsystem",
    "filter.r": "[-] ratio of the second double pole, r rho_z",
    "filter.gains": "Beard-Jones coefficients: derived (from the poles) or printed",
    "filter.frame_switch": "filter state at a frame switch Theta-bar_k: keep or rotate",
    "disturbance.type": "disturbance profile: none, paper (V.6), step, sine",
    "disturbance.amplitude": "[m/s^2] amplitude [dx, dz] of the disturbance acceleration",
    "disturbance.t_N": "[s] t_N inside (V.6)",
    "disturbance.start": "[s] start time of a step disturbance",
    "disturbance.frequency": "[Hz] frequency of a sine disturbance",
    "disturbance.phase": "[rad] phase of a sine disturbance",
    "limits.thrust_min": "[N] lowest thrust; -.inf for none",
    "limits.thrust_max": "[N] highest thrust; .inf for none",
    "limits.moment_max": "[N m] largest |pitch moment|; .inf for none",
    "no_fall.altitude_tolerance": "[m] altitude loss that counts as a fall",
    "no_fall.sink_rate_tolerance": "[m/s] sink rate that counts as a fall",
}

_INTEGER_KEYS = {"path.N", "design.j"}


def _number(key, value):
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, (int, float)):
        return int(value) if key in _INTEGER_KEYS else float(value)
    if isinstance(value, (list, tuple)):
        return [float(v) for v in value]
    return value


def _section_defaults(scenario, section):
    if section == "path":
        return asdict(scenario.path)
    if section == "simulation":
        return asdict(scenario.simulation)
    if section == "design":
        d = asdict(scenario.design)
        d["check_model"] = scenario.design.resolved_check_model
        return d
    if section == "filter":
        return asdict(scenario.filter)
    if section == "disturbance":
        return scenario.disturbance().as_dict()
    if section == "limits":
        lim = asdict(scenario.limits)
        return {"thrust_min": -math.inf if lim["thrust_min"] is None else lim["thrust_min"],
                "thrust_max": math.inf if lim["thrust_max"] is None else lim["thrust_max"],
                "moment_max": math.inf if lim["moment_max"] is None else lim["moment_max"]}
    if section == "no_fall":
        return asdict(scenario.no_fall)
    if section == "aircraft":
        data = yaml.safe_load(scenario.aircraft_file.read_text()) or {}
        flat = {k: v for k, v in data.items() if k != "aero"}
        flat.update({f"aero.{k}": v for k, v in (data.get("aero") or {}).items()})
        return {k: v for k, v in {**flat, **_flatten(scenario.aircraft_overrides)}.items()}
    raise ValueError(f"unknown section {section}")


def _flatten(mapping, prefix=""):
    out = {}
    for k, v in (mapping or {}).items():
        if isinstance(v, dict):
            out.update(_flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def declare(node, name, default, description):
    """Declare one parameter with a descriptor and return its value."""
    node.declare_parameter(name, default, ParameterDescriptor(
        description=description, dynamic_typing=True))
    return node.get_parameter(name).value


def declare_scenario(node, sections):
    """Declare ``scenario`` and the leaves of ``sections``; return the merged Scenario."""
    name = declare(node, "scenario", "S2", _DESCRIPTIONS["scenario"])
    try:
        base = load_scenario(name)
    except FileNotFoundError as exc:
        raise ParameterError(f"parameter scenario: {exc}") from None
    overrides = {}
    for section in sections:
        for key, default in _section_defaults(base, section).items():
            full = f"{section}.{key}"
            default = _number(full, default)
            value = _number(full, declare(node, full, default,
                                          _DESCRIPTIONS.get(full, f"scenario parameter {full}")))
            if value != default:
                target = "aircraft_overrides" if section == "aircraft" else section
                _set_nested(overrides.setdefault(target, {}), key, value)
    if "limits" in overrides:  # .inf in a ROS parameter means "no limit" (None)
        overrides["limits"] = {k: (None if isinstance(v, float) and math.isinf(v) else v)
                               for k, v in overrides["limits"].items()}
    try:
        return load_scenario(name, overrides)
    except TypeError as exc:
        raise ParameterError(str(exc)) from None


def _set_nested(target, dotted, value):
    parts = dotted.split(".")
    for part in parts[:-1]:
        target = target.setdefault(part, {})
    target[parts[-1]] = value


def freeze_parameters(node):
    """Reject every parameter change after start-up, with the reason."""
    def reject(params):
        names = ", ".join(p.name for p in params)
        return SetParametersResult(successful=False,
                                   reason=f"{names}: parameters are read-only while running")
    node.add_on_set_parameters_callback(reject)
