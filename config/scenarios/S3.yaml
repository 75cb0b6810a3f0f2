# Scenario 3: the disturbance (V.6) of scenario 2 against state feedback alone.
base: S2
description: "State feedback only; disturbance (V.6)."
filter:
  enabled: false
