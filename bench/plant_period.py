"""The plant node's compute per control period: what ``plant_node`` calls once per period
(``PlantSimulator.advance``, ``measure``, ``air_data``, ``wind_at``, ``disturbance_at``),
timed on a replay of the commands of an offline flight.

    python bench/plant_period.py [--scenarios S2,S2_real] [--repeats 15]

Prints, per scenario, the median over ``repeats`` replays of the mean time per period
[us] (and the best replay), so a change of the plant's code can be compared before/after
on the same machine.
"""

import argparse
import statistics
import time

from swqa_core.scenario import load_scenario
from swqa_core.sim.plant import PlantSimulator
from swqa_core.sim.simulate import simulate


def replay_time(sc, result):
    """Mean wall time [s] per control period of one replay of ``result``'s commands."""
    plant = PlantSimulator(sc, tuple(result.record.state[0]))
    tick_time = sc.simulation.tick_time
    commands = [(tick_time(n), out.thrust, out.moment) for n, out in enumerate(result.outputs[:-1])]
    started = time.perf_counter()
    for n, (t, thrust, moment) in enumerate(commands):
        plant.measure(n)
        plant.advance(t, thrust, moment)
        t1 = tick_time(n + 1)
        plant.air_data(t1)
        plant.wind_at(t1)
        plant.disturbance_at(t1)
    return (time.perf_counter() - started) / len(commands)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenarios", default="S2,S2_stall,S2_gust,S2_real")
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    for name in args.scenarios.split(","):
        sc = load_scenario(name)
        result = simulate(sc)
        times = [replay_time(sc, result) for _ in range(args.repeats)]
        print(f"{name:14s} per period: median {statistics.median(times) * 1e6:7.1f} us, "
              f"best {min(times) * 1e6:7.1f} us  ({args.repeats} replays of "
              f"{sc.simulation.control_steps} periods, {sc.simulation.substeps} RK4 steps each)")


if __name__ == "__main__":
    main()
