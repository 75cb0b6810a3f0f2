# Internal state of the controller at one control tick, for analysis and replay checks.
# Published by swqa_controller/controller_node on /swqa/controller/status with each command.

uint8 STATE_SIZE = 6

std_msgs/Header header        # stamp: sim time of the state answered
uint64 sequence               # [-] sequence number of the PlantState answered

# x = [x^ [m], dx^/dt [m/s], z^ [m], dz^/dt [m/s], theta [rad], dtheta/dt [rad/s]] (III.13),
# positions rotated into the frame Theta-bar_k (III.10)
float64[6] incremental_state
float64[6] filter_state       # x^ of the Beard-Jones filter (IV.7), same units; 0 when off
uint32 interval               # [-] k of the partition, t in (t_k, t_k+1]
float64 stability_margin      # [-] lambda_k* of (IV.4) of the model covering this interval
float64 compute_time          # [s] wall time of this controller step
