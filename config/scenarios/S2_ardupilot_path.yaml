# S2 flown by the ArduPilot baseline with its path preset: ArduPlane 4.6's tail-sitter
# transition logic with the setpoints of the reference path and the departures from
# ArduPilot's defaults that this climb needs (docs/baselines.md lists each, and why).
base: S2
description: "S2, ArduPilot baseline, path preset (tuned to follow the reference path)."
controller:
  law: ardupilot
  ardupilot:
    preset: path
