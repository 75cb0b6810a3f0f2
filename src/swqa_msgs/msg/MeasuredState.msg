# The plant state as the controller's sensors see it, at one control tick.
# Published by swqa_plant/plant_node on /swqa/plant/measured_state once per control period;
# consumed by the controller (which answers it with a ControlCommand of the same sequence)
# and the recorder. Earth axes (O X Z): X forward, Z down; pitch from the X axis, nose up.
# measured = true + bias + noise, delayed by the scenario's sensor delay (sensors section);
# with the default sensors it equals the true state of PlantState.

std_msgs/Header header        # stamp: sim time of the tick; frame_id: "earth"
uint64 sequence               # [-] control tick n the controller answers, t = n / control_rate
float64 t                     # [s] time of tick n
uint64 sample_sequence        # [-] tick whose true state was measured (n - delay, >= 0)

float64 x                     # [m] X, earth axes
float64 z                     # [m] Z, earth axes, down
float64 x_dot                 # [m/s] dX/dt
float64 z_dot                 # [m/s] dZ/dt
float64 pitch                 # [rad] Theta
float64 pitch_rate            # [rad/s] dTheta/dt
