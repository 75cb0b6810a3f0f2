# Rotor command answering one PlantState: u = u-bar + u^ of (IV.1) plus the trim.
# Published by swqa_controller/controller_node on /swqa/controller/command; consumed by
# swqa_plant, which holds it over the next control period, and by the recorder.

std_msgs/Header header        # stamp: sim time of the state answered; frame_id: "body"
uint64 sequence               # [-] sequence number of the PlantState this command answers

# Total command
float64 thrust                # [N] F = F-bar + f, total rotor thrust along body X
float64 pitch_moment          # [N m] Tq = Tq-bar + tau_q

# Parts of the command: thrust [N] / pitch moment [N m]
float64 trim_thrust           # [N] F-bar (II.7)
float64 trim_pitch_moment     # [N m] Tq-bar (II.10)
float64 feedback_thrust       # [N] first row of -F x (IV.5)
float64 feedback_pitch_moment # [N m] second row of -F x
float64 rejection_thrust      # [N] first row of u^ (IV.7); 0 without the filter
float64 rejection_pitch_moment # [N m] second row of u^
