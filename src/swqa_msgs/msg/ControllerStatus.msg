# The controller's state at one control tick, for analysis and replay checks.
# Published by swqa_controller/controller_node on /swqa/controller/status with each command.

uint8 STATE_SIZE = 6

# The values of law (controller.law; swqa_core.control.factory.LAWS)
string LAW_LQ = "lq"
string LAW_TRIM = "trim"
string LAW_PX4 = "px4"
string LAW_ARDUPILOT = "ardupilot"
# The values of phase (swqa_core.control.base.PHASES)
string PHASE_TRACK = "track"
string PHASE_OPEN_LOOP = "open_loop"
string PHASE_HOVER = "hover"
string PHASE_TRANSITION = "transition"
string PHASE_FIXED_WING = "fixed_wing"
string PHASE_BACK_TRANSITION = "back_transition"
string PHASE_ABORT = "abort"

std_msgs/Header header        # stamp: sim time of the state answered
uint64 sequence               # [-] sequence number of the MeasuredState answered

# Every law
string law                    # [-] controller.law: one of LAW_*
string phase                  # [-] one of PHASE_*: track (lq), open_loop (trim), the baselines' others
string event                  # [-] why the last phase change happened ("" before any, or none)
float64 compute_time          # [s] wall time of this controller step

# The paper's law (lq) only; zeros for the others.
# x = [x^ [m], dx^/dt [m/s], z^ [m], dz^/dt [m/s], theta [rad], dtheta/dt [rad/s]] (III.13),
# positions rotated into the frame Theta-bar_k (III.10)
float64[6] incremental_state
float64[6] filter_state       # x^ of the Beard-Jones filter (IV.7), same units; 0 when off
uint32 interval               # [-] k of the partition, t in (t_k, t_k+1]
float64 stability_margin      # [-] lambda_k* of (IV.4) of the model covering this interval

# The autopilot-style baselines (px4, ardupilot) only; NaN for the others.
float64 pitch_setpoint        # [rad] Theta_sp of the attitude loop
float64 climb_setpoint        # [m/s] of the altitude loop or the energy hold (NaN: none)
