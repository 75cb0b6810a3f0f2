"""Recording and reading rosbag2-compatible MCAP bags without rosbag2."""
