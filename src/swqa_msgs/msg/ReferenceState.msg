# Reference path and trim values of the SWQA take-off at one control tick.
# Published by swqa_reference/reference_node on /swqa/reference at the control rate
# (one message per tick of the sim clock); consumed by swqa_controller and the recorder.
# Earth axes (O X Z): X forward, Z down (gravity +g along Z); pitch measured from the
# X axis, nose up positive. SI units, angles in radians.

std_msgs/Header header        # stamp: sim time of the tick; frame_id: "earth"
uint64 sequence               # [-] control tick n, t = n / control_rate
float64 t                     # [s] time since the start of the take-off

# Path (V.1)
float64 speed                 # [m/s] V-bar, reference flight speed
float64 flight_path_angle     # [rad] Gamma-bar, reference flight path angle
float64 speed_rate            # [m/s^2] dV-bar/dt
float64 flight_path_rate      # [rad/s] dGamma-bar/dt
float64 flight_path_accel     # [rad/s^2] d2Gamma-bar/dt2

# Position, velocity and acceleration (II.4), earth axes, Z down
float64 x                     # [m] X-bar
float64 z                     # [m] Z-bar
float64 x_dot                 # [m/s] dX-bar/dt
float64 z_dot                 # [m/s] dZ-bar/dt
float64 x_ddot                # [m/s^2] d2X-bar/dt2
float64 z_ddot                # [m/s^2] d2Z-bar/dt2

# Attitude
float64 pitch                 # [rad] Theta-bar = Gamma-bar + alpha-bar
float64 pitch_rate            # [rad/s] dTheta-bar/dt (dGamma-bar/dt in the paper's reading)
float64 pitch_accel           # [rad/s^2] d2Theta-bar/dt2 used for the trim moment (II.10)
float64 angle_of_attack       # [rad] alpha-bar (II.8) or exact (II.6)

# Trim values (II.7)-(II.10)
float64 thrust                # [N] F-bar, total rotor thrust along the body X axis
float64 pitch_moment          # [N m] Tq-bar, rotor pitching moment (II.10)
float64 lift                  # [N] L-bar
float64 drag                  # [N] D-bar
float64 aero_moment           # [N m] M-bar, wing moment about the quarter chord

# Partition (III.10): t in (t_k, t_k+1]
uint32 interval               # [-] k, 0..N-1
float64 frame_angle           # [rad] Theta-bar_k = Theta-bar(t_k), the frame of x^, z^
