# S2 flown by the PX4 baseline with its path preset: PX4 v1.15's transition logic with the
# setpoints of the reference path and the departures from PX4's defaults that this climb
# needs (docs/baselines.md lists each, and why).
base: S2
description: "S2, PX4 baseline, path preset (tuned to follow the reference path)."
controller:
  law: px4
  px4:
    preset: path
