<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The bag player's Fast DDS profile (swqa_bag/player_node.py loads it in place of
  fastdds.xml): as fastdds.xml, but a writer announces unacknowledged samples every 1 ms,
  so wait_for_all_acked() after each message, the player's lock-step, takes about a
  millisecond rather than a heartbeat period. What follows is fastdds.xml's note:

  Fast DDS defaults for every process of the bench (set by scripts/env.sh and the
  project's launchers through FASTRTPS_DEFAULT_PROFILES_FILE). ROS QoS still comes from
  the code; these only set the reliability protocol's timers and the announcements:
  - a writer announces unacknowledged samples every 100 ms (default 3 s): a sample sent
    while the reader side was still matching is repaired within 0.1 s. A period of 1 ms
    repaired faster but cost the lock-step graph a sixth to a third of its speed in
    heartbeats and acknowledgements (bench/sil.py, option dds-profile; docs/design.md); the
    bag player, whose lock-step waits for acknowledgements, loads fastdds_player.xml;
  - a reader answers a heartbeat at once (default 5 ms);
  - a reader may hold up to 1 000 000 samples (default 5000). A reader in its writer's own
    process (nodes composed in one process) counts every sample the writer still keeps,
    taken or not, and the writers keep every tick of a flight (swqa_graph.topics.tick_qos):
    at the default, delivery stopped after 5000 ticks and a composed lock-step flight
    longer than 25 s at 200 Hz hung (docs/design.md).
  - a participant announces itself every 0.25 s (default 3 s): one that starts while the
    others are up often misses their answer to its first announcement and finds them only
    at their next periodic one (3 of 10 late joins took 0.74-2.5 s here with the default;
    docs/two-hosts.md).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="swqa_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <publisher profile_name="swqa_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>1000000</nanosec></heartbeatPeriod>
    </times>
  </publisher>
  <subscriber profile_name="swqa_reader" is_default_profile="true">
    <topic>
      <resourceLimitsQos><max_samples>1000000</max_samples></resourceLimitsQos>
    </topic>
    <times>
      <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
    </times>
  </subscriber>
</profiles>
