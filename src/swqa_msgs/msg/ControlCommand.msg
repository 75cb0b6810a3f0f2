# Rotor command answering one MeasuredState: the law's total and its named parts.
# Published by the controller on /swqa/controller/command; consumed by swqa_plant, which
# holds it over the next control period (through its actuator model), and by the recorder.
# The paper's law (controller.law lq) has the parts trim (F-bar, Tq-bar of (II.7)-(II.10)),
# feedback (-F x of (IV.5)) and rejection (u^ of (IV.7)); the baselines name theirs
# (docs/baselines.md).

uint8 MAX_PARTS = 6

std_msgs/Header header        # stamp: sim time of the state answered; frame_id: "body"
uint64 sequence               # [-] sequence number of the MeasuredState this command answers

# Total command
float64 thrust                # [N] F, total rotor thrust along the body X axis
float64 pitch_moment          # [N m] Tq, rotor pitching moment

# Named parts, in order; they sum to the totals. Unused slots are 0.
string part_names             # [-] comma-separated names of the parts, e.g. "trim,feedback,rejection"
float64[6] part_thrust        # [N] the thrust of each part
float64[6] part_pitch_moment  # [N m] the pitch moment of each part
