"""Scenario keys as declared ROS parameters, from the schema in one loop.

Each node declares ``scenario`` (a name under config/scenarios/ or a YAML path; the empty
string for none) and then every key of the schema (``swqa-scenario keys``) as a typed,
read-only parameter named ``<section>.<key>``, with the scenario file's value as default,
a ``FloatingPointRange``/``IntegerRange`` where the key has a range, and the unit and
description in the descriptor. Values given with ``-p`` or ``--params-file`` override the
file's; the scenario is then resolved by swqa_core, whose ParameterError names the key.
``swqa-run`` hands every node one params file holding the whole resolved scenario
(``swqa-scenario params``), so every node flies the same numbers.

A parameter the node did not declare (a misspelt key, a key of another node) stops it
with a message naming it (``reject_undeclared``): rclpy alone would ignore it silently.
"""

import math

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterType)
from rclpy.exceptions import (InvalidParameterTypeException, InvalidParameterValueException,
                              ParameterException)

from swqa_core.errors import ParameterError
from swqa_core.schema import describe, suggest

__all__ = ["declare", "declare_scenario", "reject_undeclared"]

_TYPES = {"float": ParameterType.PARAMETER_DOUBLE, "int": ParameterType.PARAMETER_INTEGER,
          "bool": ParameterType.PARAMETER_BOOL, "str": ParameterType.PARAMETER_STRING,
          "vector": ParameterType.PARAMETER_DOUBLE_ARRAY}


def _descriptor(key):
    d = ParameterDescriptor(description=describe(key), read_only=True, type=_TYPES[key.kind])
    low = key.ge if key.ge is not None else key.gt
    high = key.le if key.le is not None else key.lt
    if key.kind == "float" and (low is not None or high is not None):
        d.floating_point_range = [FloatingPointRange(
            from_value=-math.inf if low is None else float(low),
            to_value=math.inf if high is None else float(high), step=0.0)]
    elif key.kind == "int" and (low is not None or high is not None):
        d.integer_range = [IntegerRange(from_value=-2 ** 63 if low is None else int(low),
                                        to_value=2 ** 63 - 1 if high is None else int(high),
                                        step=1)]
    if key.choices:
        d.additional_constraints = "one of: " + ", ".join(key.choices)
    return d


def _declare(node, name, default, descriptor):
    try:
        node.declare_parameter(name, default, descriptor)
    except (InvalidParameterTypeException, InvalidParameterValueException,
            ParameterException) as exc:
        raise ParameterError(f"parameter {name}: {exc}") from None
    return node.get_parameter(name).value


def declare(node, name, default, description, **descriptor):
    """Declare one read-only node parameter with its type from ``default``; its value."""
    return _declare(node, name, default,
                    ParameterDescriptor(description=description, read_only=True, **descriptor))


def declare_scenario(node):
    """Declare ``scenario`` and every scenario key; return the resolved Scenario."""
    # Imported here: the recorder and the player, which declare no scenario, skip it.
    from swqa_core.scenario import load_scenario, scenario_keys
    name = declare(node, "scenario", "S2", "scenario name under config/scenarios/ or a YAML "
                   "path whose values are the defaults; '' for none (the schema defaults)")
    try:
        base = load_scenario(name if name else {})
    except FileNotFoundError as exc:
        raise ParameterError(f"parameter scenario: {exc}") from None
    defaults = base.flat()
    keys = scenario_keys()
    entries = [(name, list(v) if isinstance(v, tuple) else v, _descriptor(keys[name]))
               for name, v in defaults.items()]
    try:        # one call: one parameter event for all of them, not one per key
        node.declare_parameters("", entries)
    except (InvalidParameterTypeException, InvalidParameterValueException,
            ParameterException) as exc:
        text, _, name = str(exc).rpartition(": ")   # rclpy ends its messages with the name
        raise ParameterError(f"parameter {name}: {text}" if text else f"parameter {exc}") \
            from None
    given = {name: node.get_parameter(name).value for name in defaults
             if name in node._parameter_overrides}   # rclpy keeps the -p / params-file values
    if not given:
        return base
    return load_scenario(name if name else {}, overrides=given, override_source="ROS parameter")


def reject_undeclared(node):
    """Stop (ParameterError) on a parameter given to the node that it never declared.

    Call at the end of the node's __init__, once everything is declared."""
    declared = set(node._parameters)
    unknown = sorted(set(node._parameter_overrides) - declared)
    if unknown:
        raise ParameterError(
            "; ".join(f"unknown parameter {name}{suggest(name, declared)}" for name in unknown)
            + f" (node {node.get_name()} does not take it)")
