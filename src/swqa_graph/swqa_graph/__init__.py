"""ROS 2 glue shared by the SWQA nodes: topic names and QoS, message conversions,
scenario parameters, the spin loop; and the ROS-free process tools of the runner."""
