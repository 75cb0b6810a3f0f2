"""A node's parameters from the schema: the scenario keys and the node's own settings,
declared by one loop, checked by one function, resolved once.

Every node is a ``SwqaNode``: rclpy then declares each value given with ``-p`` or
``--params-file`` as a parameter of its own (``automatically_declare_parameters_from_
overrides``), which is how the node learns, through rclpy's public API, what it was
given. ``declare_node_parameters(node, settings_cls, scenario=True)`` then

1. sorts what was given: ``scenario`` (a name under config/scenarios/ or a YAML path; ''
   for none), scenario keys (``<section>.<key>``, ``swqa-scenario keys``), the node's
   own settings (the fields of ``settings_cls``, a schema section: swqa_plant.settings,
   swqa_bag.settings, ...), and anything else, which stops the node naming it;
2. checks each value against its key's declaration (schema.coerce: type, range,
   choices), so an error names the key, its value and that it is a ROS parameter;
3. resolves the scenario once: ``load_scenario(scenario, overrides=given)``;
4. declares every key again, read-only, with its resolved value and a descriptor (type,
   unit and description, range or choices): ``ros2 param describe`` shows them.

``swqa-run`` hands every node one params file with the whole resolved scenario
(swqa_graph.params_file), so every node flies the same numbers.
"""

import math

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterType)
from rclpy.exceptions import (InvalidParameterTypeException, InvalidParameterValueException,
                              ParameterException)
from rclpy.node import Node

from swqa_core.errors import ParameterError
from swqa_core.schema import build, coerce, describe, keys, suggest

__all__ = ["SwqaNode", "declare_node_parameters", "NodeParameters", "ORIGIN"]

ORIGIN = "ROS parameter"
# Parameters rclpy declares on every node itself.
_RCLPY_OWN = frozenset({"use_sim_time", "start_type_description_service"})
_TYPES = {"float": ParameterType.PARAMETER_DOUBLE, "int": ParameterType.PARAMETER_INTEGER,
          "bool": ParameterType.PARAMETER_BOOL, "str": ParameterType.PARAMETER_STRING,
          "vector": ParameterType.PARAMETER_DOUBLE_ARRAY,
          "strings": ParameterType.PARAMETER_STRING_ARRAY}


class SwqaNode(Node):
    """A Node that holds what it was given as parameters (see the module docstring).

    A value rclpy cannot type (``-p topics:=[]``: an empty list) stops the node with a
    ParameterError instead of rclpy's ValueError."""

    def __init__(self, node_name, **options):
        try:
            super().__init__(node_name, automatically_declare_parameters_from_overrides=True,
                             **options)
        except ValueError as exc:
            raise ParameterError(f"{node_name}: a parameter has no type ({exc}); give an "
                                 f"empty list as [''] or leave the parameter out") from None


class NodeParameters:
    """What ``declare_node_parameters`` returns: the resolved ``scenario`` (or None) and the
    node's ``settings`` object (or None)."""

    def __init__(self, scenario, settings):
        self.scenario, self.settings = scenario, settings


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


def _ros_value(value):
    return list(value) if isinstance(value, tuple) else value


def declare_node_parameters(node, settings_cls=None, scenario=True):
    """Sort, check, resolve and declare the node's parameters (module docstring); a
    NodeParameters. ParameterError naming the parameter for anything it was not given
    right."""
    from swqa_core.scenario import load_scenario, scenario_keys
    origin = f"{ORIGIN} of {node.get_name()}"
    given = {name: p.value for name, p in node.get_parameters_by_prefix("").items()
             if name not in _RCLPY_OWN}
    own = {k.name: k for k in keys(settings_cls)} if settings_cls is not None else {}
    known = dict(own)
    if scenario:
        known.update(scenario_keys())
        known["scenario"] = None
    unknown = sorted(set(given) - set(known))
    if unknown:
        raise ParameterError(
            "; ".join(f"unknown parameter {name}{suggest(name, known)}" for name in unknown)
            + f" ({node.get_name()} does not take it)")
    values = {}
    for name, key in own.items():
        values[name] = coerce(key, given[name], origin) if name in given else key.default
    settings = build(settings_cls, values, {n: origin for n in given}) if own else None
    resolved = None
    if scenario:
        spec = given.get("scenario", "S2")
        if not isinstance(spec, str):
            raise ParameterError(f"scenario = {spec!r} ({origin}): must be a scenario name "
                                 f"or a YAML path")
        overrides = {n: v for n, v in given.items() if n in known and n not in own
                     and n != "scenario"}
        try:
            resolved = load_scenario(spec if spec else {}, overrides=overrides,
                                     override_source=origin)
        except FileNotFoundError as exc:
            raise ParameterError(f"scenario = {spec!r} ({origin}): {exc}") from None
    entries = [(name, _ros_value(value), _descriptor(own[name]))
               for name, value in values.items()]
    if resolved is not None:
        scenario_keys_ = scenario_keys()
        entries.append(("scenario", spec, ParameterDescriptor(
            description="scenario name under config/scenarios/ or a YAML path whose values "
                        "are the defaults; '' for none (the schema defaults)", read_only=True,
            type=ParameterType.PARAMETER_STRING)))
        entries += [(name, _ros_value(value), _descriptor(scenario_keys_[name]))
                    for name, value in resolved.flat().items()]
    for name in given:
        node.undeclare_parameter(name)
    try:        # one call: one parameter event for all of them, not one per key
        node.declare_parameters("", entries, ignore_override=True)
    except (InvalidParameterTypeException, InvalidParameterValueException,
            ParameterException) as exc:
        raise ParameterError(f"{node.get_name()}: {exc}") from None
    return NodeParameters(resolved, settings)
