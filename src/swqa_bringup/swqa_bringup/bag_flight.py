"""The graph's bags as flights: the scenario a bag flew, and its FlightRecord (ROS-free).

A bag of the graph stores its resolved scenario (metadata.yaml custom_data
``swqa.resolved_scenario``, and the MCAP metadata record ``swqa``); analyses of a bag use
that, never today's config/. Bags recorded before that layout name only a scenario file
and its overrides: they are refused with a message, unless the caller names the scenario
to read them against (``--scenario``).
"""

import numpy as np
import yaml

from swqa_core.sim.record import REF_FIELDS, FlightRecord
from swqa_core.design.reference import MESSAGE_FIELDS
from swqa_core.errors import ParameterError
from swqa_core.scenario import load_scenario
from swqa_graph import names

__all__ = ["bag_scenario", "flight_record", "stored_scenario_text", "OldBagLayout"]


class OldBagLayout(ParameterError):
    """A bag that does not store its resolved scenario."""


def stored_scenario_text(contents):
    """The resolved scenario YAML a bag stores, or None."""
    text = contents.custom_data.get("swqa.resolved_scenario")
    if text is None:
        text = contents.mcap_metadata.get("swqa", {}).get("swqa.resolved_scenario")
    return text


def bag_scenario(contents, sets=(), scenario=None):
    """The resolved Scenario a bag flew, with ``sets`` (``--set`` strings) on top.

    ``scenario`` (a name or path) reads the bag against that scenario file instead: the
    way to analyse a bag of the old layout. ParameterError (OldBagLayout) otherwise.
    """
    if scenario is not None:
        return load_scenario(scenario, sets=sets)
    text = stored_scenario_text(contents)
    if text is None:
        old = contents.custom_data.get("swqa.scenario")
        what = (f"it names scenario {old!r} and overrides "
                f"{contents.custom_data.get('swqa.scenario_overrides', '{}')} but not their "
                f"values (recorded before bags stored the resolved scenario)"
                if old else "it holds no scenario")
        raise OldBagLayout(f"bag {contents.path}: {what}; re-record it, or name the scenario "
                           f"to read it against (--scenario NAME|PATH)")
    try:
        mapping = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ParameterError(f"bag {contents.path}: its stored scenario is not YAML: {exc}") \
            from None
    return load_scenario(mapping, sets=sets)


def flight_record(contents, scenario):
    """FlightRecord of a bag of the graph: true states 0..n, their references, the commands
    and the plant models' series, as the offline simulator records them.

    The thrust of sample i < n is the one the plant held over period i (PlantState i+1);
    the last is the answering command after the actuator limits. With an actuator model,
    commanded thrust (the commands) and actual thrust (PlantState.actual_thrust; at t_0
    the first held thrust) come too; with wind, the wind at each sample.
    """
    states = {m.sequence: m for m in contents.messages.get(names.PLANT_STATE, [])}
    refs = {m.sequence: m for m in contents.messages.get(names.REFERENCE, [])}
    cmds = {m.sequence: m for m in contents.messages.get(names.COMMAND, [])}
    n = max(states) if states else -1
    seqs = [s for s in range(n + 1) if s in states and s in refs]
    if len(seqs) != n + 1 or n < 1:
        raise ValueError(f"bag {contents.path}: states or references missing "
                         f"({len(states)} states, {len(refs)} references, last {n})")
    st = [states[s] for s in seqs]
    thrust = [states[s + 1].thrust for s in seqs[:-1]]
    moment = [states[s + 1].pitch_moment for s in seqs[:-1]]
    last = cmds.get(n)
    t_last, m_last = (scenario.actuators.apply(last.thrust, last.pitch_moment)[:2]
                      if last is not None else (np.nan, np.nan))
    modelled = not scenario.actuators.ideal
    # Commanded thrust of sample i: what the plant was asked to hold over period i
    # (PlantState i+1; a lost command on a lossy link leaves what the plant held); of
    # the last sample, the command answering it (NaN if none came).
    commanded = [states[s + 1].commanded_thrust for s in seqs[:-1]]
    commanded.append(last.thrust if last is not None else np.nan)
    return FlightRecord(
        t=np.array([m.t for m in st]),
        state=np.array([[m.x, m.z, m.x_dot, m.z_dot, m.pitch, m.pitch_rate] for m in st]),
        ref={f: np.array([getattr(refs[s], MESSAGE_FIELDS[f]) for s in seqs])
             for f in REF_FIELDS},
        thrust=np.array(thrust + [t_last]), moment=np.array(moment + [m_last]),
        wind=(np.array([[m.wind_x, m.wind_z] for m in st]) if scenario.wind.active else None),
        commanded_thrust=np.array(commanded) if modelled else None,
        actual_thrust=(np.array([st[1].thrust] + [m.actual_thrust for m in st[1:]])
                       if modelled else None),
        alpha=np.array([m.angle_of_attack for m in st]))
