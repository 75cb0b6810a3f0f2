"""The closed loop compiled: F flights of a compiled law (lq, trim) and their plants,
tick by tick, in one kernel call.

Per flight and per tick n at t_n = n / control_rate, in the order of the plant node's
and the controller node's calls (sim.simulate.fly is the same loop in Python):

    record the state, the wind and alpha at t_n      (wind_at, angle_of_attack)
    measured = the sensors at tick n                 (model.sensors.measure)
    command = the law's step                         (control.lq_bj.control_step)
    hold it over the period (the last: its limits)   (sim.plant.advance_period)

``fly_flight`` is that loop for one flight; ``fly_flights`` packs the flights' plants
(fresh PlantSimulators: their records, states and the normals of the whole flight,
``PlantSimulator.draws``), laws and reference rows into arrays, flies them on one
thread (a plain loop) or on several (``jit.prange`` over flights) and returns the
series. ``simulate`` flies one flight through it with the per-tick details; a campaign
(swqa_core.campaign.engine) flies a chunk's flights. The kernels are those of the
scalar path, so a flight's numbers are the same whoever flies it, bit for bit, and never
depend on the other flights of its call.
"""

import threading
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numpy as np

from .. import jit
from ..control.lq_bj import COMMAND_SIZE, REFERENCE, control_step
from ..jit import kernel
from ..model.actuators import limit
from ..model.disturbance import NONE, shape_key, shape_row
from ..model.dynamics import angle_of_attack
from ..model.sensors import measure
from ..model.wind import wind_at
from .plant import REPORT, advance_period

__all__ = ["SERIES_COLUMNS", "DETAIL_COLUMNS", "FlownFlights", "fly_flight", "fly_flights",
           "reference_rows"]

# The series of every tick (8, F, n+1): the command as the actuators held it (the last
# one: its limits only), the wind, the command as the law asked, the actual thrust the
# body felt (sample 0: the first held command), alpha of the plant's air data, and
# whether a limit acted over the period that starts at the tick (0 at the last tick).
SERIES_COLUMNS = ("thrust", "moment", "wind_x", "wind_z", "commanded_thrust",
                  "actual_thrust", "alpha", "limited")
_THRUST, _MOMENT, _WIND_X, _WIND_Z, _COMMANDED, _ACTUAL, _ALPHA, _LIMITED = range(8)
# The details of every tick (for one flight's SimulationResult): the measured state (6),
# the law's COMMAND (18) and the REPORT of the period that starts at the tick (11; zeros
# at the last tick).
DETAIL_COLUMNS = (("measured", 6), ("command", COMMAND_SIZE), ("report", len(REPORT)))
_DETAILS = 6 + COMMAND_SIZE + len(REPORT)


class FlownFlights(NamedTuple):
    """What ``fly_flights`` returns: ``states`` (F, n+1, 6) the true states of the ticks,
    ``series`` (8, F, n+1) of SERIES_COLUMNS (each a contiguous (F, n+1) series),
    ``details`` (F, n+1, 35) of DETAIL_COLUMNS or None."""

    states: np.ndarray
    series: np.ndarray
    details: object


@kernel
def fly_flight(plant, body, actuators, turbulence, line, turbulence_normals, noise_normals,
               shapes, law, law_state, references, control_rate, states, series, details):
    """Fly one flight from tick 0 (module docstring).

    Parameters
    ----------
    plant : PLANT record; body (8,), actuators (ACTUATOR_STATE), turbulence
        (TURBULENCE), line (d + 1, 6): its states at tick 0, updated.
    turbulence_normals : (3 substeps n,) the turbulence's normals (empty without it).
    noise_normals : (6 (n + 1),) the sensor noise's normals (empty without noise).
    shapes : (n, 1 + 2 substeps) the disturbance's shapes of each period (``shape_table``;
        unused without a disturbance).
    law : LAW record; law_state : LAW_STATE record at its reset, updated.
    references : (n + 1, 9) the REFERENCE rows of the ticks.
    control_rate : float, Hz.
    states : (n + 1, 6), series : (8, n + 1), written; details : (n + 1, 35) written, or
        (0, 35) for none.
    """
    ticks = references.shape[0]
    n = ticks - 1
    per_period = 3 * plant["substeps"]
    noisy = plant["sensors"]["noisy"]
    windy = plant["windy"]
    keep = details.shape[0] > 0
    measured = np.empty(6)
    command = np.empty(COMMAND_SIZE)
    report = np.zeros(11)
    forcing = np.zeros((plant["substeps"], 12))
    for i in range(ticks):
        t = i / control_rate
        for j in range(6):
            states[i, j] = body[j]
        wx, wz = 0.0, 0.0
        if windy:
            wx, wz = wind_at(plant["wind"], turbulence, t)
        series[_WIND_X, i], series[_WIND_Z, i] = wx, wz
        series[_ALPHA, i] = angle_of_attack(body[2], body[3], body[4], wx, wz)[1]
        noise = noise_normals[6 * i:6 * i + 6] if noisy else noise_normals
        measure(plant["sensors"], line, i, body[:6], noise, measured)
        control_step(law, law_state, measured, references[i], command)
        series[_COMMANDED, i] = command[0]
        if i == n:
            thrust, moment, _ = limit(plant["actuators"], command[0], command[1])
            series[_LIMITED, i] = 0.0
            report[:] = 0.0
        else:
            advance_period(plant, body, actuators, turbulence, t, command[0], command[1],
                           turbulence_normals[per_period * i:per_period * (i + 1)], shapes[i],
                           forcing, report)
            if i == 0:
                series[_ACTUAL, 0] = report[0]
            series[_ACTUAL, i + 1] = report[5]
            series[_LIMITED, i] = report[2]
            thrust, moment = report[0], report[1]
        series[_THRUST, i], series[_MOMENT, i] = thrust, moment
        if keep:
            for j in range(6):
                details[i, j] = measured[j]
            for j in range(COMMAND_SIZE):
                details[i, 6 + j] = command[j]
            for j in range(11):
                details[i, 6 + COMMAND_SIZE + j] = report[j]


@kernel
def _fly_serial(plants, bodies, actuators, turbulence, lines, turbulence_normals,
                noise_normals, shapes, shape_index, laws, law_index, law_states, references,
                reference_index, control_rate, states, series, details):
    for f in range(plants.shape[0]):
        fly_flight(plants[f], bodies[f], actuators[f], turbulence[f], lines[f],
                   turbulence_normals[f], noise_normals[f], shapes[shape_index[f]],
                   laws[law_index[f]], law_states[f], references[reference_index[f]],
                   control_rate, states[f], series[:, f], details[f])


@kernel(parallel=True)
def _fly_parallel(plants, bodies, actuators, turbulence, lines, turbulence_normals,
                  noise_normals, shapes, shape_index, laws, law_index, law_states, references,
                  reference_index, control_rate, states, series, details):
    for f in jit.prange(plants.shape[0]):
        fly_flight(plants[f], bodies[f], actuators[f], turbulence[f], lines[f],
                   turbulence_normals[f], noise_normals[f], shapes[shape_index[f]],
                   laws[law_index[f]], law_states[f], references[reference_index[f]],
                   control_rate, states[f], series[:, f], details[f])


@kernel
def shape_table(disturbances, control_rate, step, out):
    """The ``shape_row`` of each period k, from t_k = k / control_rate, of the
    disturbance ``disturbances[0]`` into ``out`` (n, 1 + 2 substeps)."""
    for k in range(out.shape[0]):
        shape_row(disturbances[0], k / control_rate, step, out[k])


_parallel_lock = threading.Lock()     # numba's threading layers: one parallel call at a time
_CHUNK = 4                            # flights per hand-out of the parallel loop


def reference_rows(refs):
    """(n + 1, 9) float array: the REFERENCE fields of the ReferenceSamples ``refs``."""
    return np.array([[getattr(r, name) for name in REFERENCE] for r in refs], dtype=float)


def _table(objects):
    """(unique objects in order of first appearance, index of each object) by identity."""
    seen, unique, index = {}, [], np.empty(len(objects), dtype=np.int64)
    for k, obj in enumerate(objects):
        key = id(obj)
        if key not in seen:
            seen[key] = len(unique)
            unique.append(obj)
        index[k] = seen[key]
    return unique, index


def _records(arrays):
    """(F,) structured array of F (1,) ones of one dtype (assigned one by one:
    np.concatenate promotes structured dtypes field by field, 50 times slower)."""
    out = np.empty(len(arrays), dtype=arrays[0].dtype)
    for k, a in enumerate(arrays):
        out[k] = a[0]
    return out


def _shapes(records, control_rate, periods, substeps):
    """(shape tables (S, n, 1 + 2 substeps), index (F,)): the disturbance shapes of the
    distinct profiles of the flights' PLANT ``records`` (``shape_key``), each computed
    once."""
    keys, index = {}, np.zeros(len(records), dtype=np.int64)
    first = []
    for k in range(len(records)):
        d = records[k]["disturbance"]
        if int(d["type"]) == NONE:
            continue
        key = shape_key(d)
        if key not in keys:
            keys[key] = len(first)
            first.append(k)
        index[k] = keys[key]
    out = np.zeros((max(len(first), 1), periods, 1 + 2 * substeps))
    step = float(records[0]["step"])
    for j, k in enumerate(first):
        shape_table(np.ascontiguousarray(records[k:k + 1]["disturbance"]),
                    float(control_rate), step, out[j])
    return out, index


def fly_flights(plants, laws, references, control_rate, details=False, threads=1,
                write_back=False):
    """Fly F flights from tick 0 in one kernel call.

    Parameters
    ----------
    plants : F PlantSimulators at tick 0, of one tick clock and sensor delay (their
        streams are advanced: each is flown once).
    laws : F compiled laws (ControlLaw or TrimLaw, reset); one object may serve several
        flights (each flight steps its own copy of the law's state).
    references : F (n + 1, 9) arrays of REFERENCE rows (``reference_rows``); one array
        may serve several flights.
    control_rate : float, Hz (the clock of ``simulation.tick_time``).
    details : bool, also return the per-tick DETAIL_COLUMNS.
    threads : int, numba threads over the flights (1: a plain loop on this thread).
    write_back : bool, leave each plant and law in the state of its flight's end, as the
        tick-by-tick calls would (then each law may serve one flight only).

    Returns
    -------
    FlownFlights.
    """
    count = len(plants)
    if any(p.sensors.tick != 0 for p in plants):
        raise ValueError("fly_flights: a plant that has measured already (fly from tick 0)")
    periods = references[0].shape[0] - 1
    substeps = int(plants[0].record[0]["substeps"])
    laws, law_index = _table(laws)
    tables, reference_index = _table(references)
    records = _records([p.record for p in plants])
    shapes, shape_index = _shapes(records, control_rate, periods, substeps)
    turbulent = [p.wind is not None and p.wind.turbulence is not None for p in plants]
    noisy = [p.sensors.normals is not None for p in plants]
    turbulence_normals = np.zeros((count, 3 * substeps * periods if any(turbulent) else 0))
    noise_normals = np.zeros((count, 6 * (periods + 1) if any(noisy) else 0))
    fills = ([(p.wind.turbulence.normals, turbulence_normals[k])
              for k, p in enumerate(plants) if turbulent[k]]
             + [(p.sensors.normals, noise_normals[k]) for k, p in enumerate(plants) if noisy[k]])
    if threads > 1 and len(fills) > 1:        # numpy draws without the GIL: side by side
        with ThreadPoolExecutor(min(int(threads), len(fills))) as pool:
            list(pool.map(lambda fill: fill[0].take_into(fill[1]), fills))
    else:
        for normals, row in fills:
            normals.take_into(row)
    args = (records, np.stack([p.body for p in plants]),
            _records([p.actuator_dynamics.state for p in plants]),
            _records([p.turbulence for p in plants]),
            np.stack([p.sensors.line for p in plants]), turbulence_normals, noise_normals,
            shapes, shape_index, _records([law.record for law in laws]), law_index,
            _records([laws[k].state for k in law_index]), np.stack(tables), reference_index,
            float(control_rate))
    ticks = periods + 1
    states = np.empty((count, ticks, 6))
    series = np.zeros((len(SERIES_COLUMNS), count, ticks))
    kept = np.empty((count, ticks if details else 0, _DETAILS))
    if threads > 1 and count > 1:
        import numba
        with _parallel_lock:
            before = numba.get_num_threads()
            numba.set_num_threads(min(int(threads), numba.config.NUMBA_NUM_THREADS))
            # flights handed out a few at a time (not one static share per thread): a
            # thread that other work on the machine delays does not hold the rest back
            chunk = numba.set_parallel_chunksize(_CHUNK)
            try:
                _fly_parallel(*args, states, series, kept)
            finally:
                numba.set_parallel_chunksize(chunk)
                numba.set_num_threads(before)
    else:
        _fly_serial(*args, states, series, kept)
    if write_back:
        if len(laws) != count:
            raise ValueError("write_back: a law serves several flights")
        for k, (plant, law) in enumerate(zip(plants, laws)):
            plant.body[:] = args[1][k]
            plant.actuator_dynamics.state[0] = args[2][k]
            plant.turbulence[0] = args[3][k]
            plant.sensors.line[:] = args[4][k]
            plant.sensors.tick = ticks
            law.state[0] = args[11][k]
    return FlownFlights(states, series, kept if details else None)
