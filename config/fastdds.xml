<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS defaults for every process of the bench (set by scripts/env.sh and the
  project's launchers through FASTRTPS_DEFAULT_PROFILES_FILE). ROS QoS still comes from
  the code; these only shorten the reliability protocol's timers:
  - a writer announces unacknowledged samples every 1 ms (default 3 s), so a sample
    sent while the reader side was still matching is repaired at once, not 3 s later
    (or never, when the writer exits first);
  - a reader answers a heartbeat at once (default 5 ms), which makes
    wait_for_all_acked() a fast lock-step for the bag player.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <publisher profile_name="swqa_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>1000000</nanosec></heartbeatPeriod>
    </times>
  </publisher>
  <subscriber profile_name="swqa_reader" is_default_profile="true">
    <times>
      <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
    </times>
  </subscriber>
</profiles>
