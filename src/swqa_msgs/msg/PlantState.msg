# True state of the simulated SWQA (nonlinear dynamics (II.1)-(II.2)) at one control tick.
# Published by swqa_plant/plant_node on /swqa/plant/state once per control period; consumed
# by the recorder and analysis (the controller answers MeasuredState, what its sensors see).
# Earth axes (O X Z): X forward, Z down; pitch from the X axis, nose up positive.

std_msgs/Header header        # stamp: sim time of the state; frame_id: "earth"
uint64 sequence               # [-] control tick n of this state, t = n / control_rate
float64 t                     # [s] time since the start of the take-off

# Rigid-body state
float64 x                     # [m] X, earth axes
float64 z                     # [m] Z, earth axes, down
float64 x_dot                 # [m/s] dX/dt
float64 z_dot                 # [m/s] dZ/dt
float64 pitch                 # [rad] Theta
float64 pitch_rate            # [rad/s] dTheta/dt

# Air data: of the air-relative velocity (dX/dt - w_x, dZ/dt - w_z), in the wind at t
float64 airspeed              # [m/s] V
float64 flight_path_angle     # [rad] Gamma_a = atan2(-(dZ/dt - w_z), dX/dt - w_x)
float64 angle_of_attack       # [rad] alpha = Theta - Gamma_a, wrapped to (-pi, pi]
float64 lift                  # [N] L(V, alpha) of the scenario's aerodynamics (aero.model)
float64 drag                  # [N] D(V, alpha)
float64 aero_moment           # [N m] M(V, alpha), about the quarter chord
float64 wind_x                # [m/s] w_x, air-mass velocity along X at t
float64 wind_z                # [m/s] w_z, along Z (down) at t

# Input over the period that ended at t (NaN at sequence 0: no period has ended, and the
# command the body feels from t_0 on answers this state; offline records it at t_0)
float64 thrust                # [N] F held over the period (after limits and rate limits)
float64 pitch_moment          # [N m] Tq held over the period
float64 commanded_thrust      # [N] F as the controller asked for that period
float64 commanded_pitch_moment # [N m] Tq as asked
float64 actual_thrust         # [N] what the body feels at t (after the actuator lag; = thrust without one)
float64 actual_pitch_moment   # [N m]
float64 disturbance_x         # [m/s^2] d_x added to d2X/dt2 at t
float64 disturbance_z         # [m/s^2] d_z added to d2Z/dt2 at t

# Health
uint64 commands_rejected      # [-] commands refused so far (NaN/Inf, malformed or wrong sequence)
uint64 commands_foreign       # [-] commands ignored so far: sent by a publisher that is not the controller
uint64 commands_late          # [-] periods that began without the answering command
bool command_stale            # true: no valid command for longer than the timeout (failsafe)
bool thrust_clipped           # true: [thrust_min, thrust_max] acted in the last period
bool moment_clipped           # true: moment_max acted
bool thrust_rate_limited      # true: thrust_rate_max acted
bool moment_rate_limited      # true: moment_rate_max acted
