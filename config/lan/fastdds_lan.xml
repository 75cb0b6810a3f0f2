<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile for the SWQA graph on two computers of one LAN (docs/two-hosts.md):
  the simulation host 192.168.1.10 (plant, reference, recorder) and the controller host
  192.168.1.20 (controller). The same file serves both computers: put your two
  addresses in place of these, everywhere they occur, e.g.
      sed -e s/192.168.1.10/$SIM_IP/g -e s/192.168.1.20/$CONTROLLER_IP/g \
          config/lan/fastdds_lan.xml > ~/swqa_lan.xml
  and load it with config/lan/lan.env (ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT:
  with LOCALHOST or SUBNET, rmw_fastrtps would change the transports and peers below).
  tests/test_two_hosts.py flies the graph across two network namespaces with exactly
  this file, the addresses substituted.

  - Transport: UDPv4 only (no shared memory: useBuiltinTransports false), on the LAN
    address only (the allowlist; an entry that is not an address of this computer is
    ignored, so the file lists both). Traffic between the processes of one host goes
    over that address too.
  - Discovery: unicast to the initial peers only, no multicast: the metatraffic unicast
    locator (any address of the allowlist, the domain's well-known port) keeps Fast DDS
    from adding its default multicast locator 239.255.0.1. A peer without a port stands
    for participants 0 .. maxInitialPeersRange-1 of the domain on that address: 8 is the
    most ROS processes of this domain one host may run (the simulation host runs 3).
  - Announcements every 0.25 s (Fast DDS default: 3 s). A participant that starts while
    the others are already up often misses their immediate answer to its first
    announcement and then finds them only at their next periodic one: up to 3 s with
    the default, enough to miss the plant's 1 s command timeout at the start of a
    lock-step run; 0.25 s bounds it, for about 80 kB/s of announcements between the two
    hosts (docs/two-hosts.md has the measurements).
  - Reliability timers and the readers' sample limit: the same as config/fastdds.xml
    (100 ms heartbeat, immediate heartbeat response, 1 000 000 samples), which the
    default single-host runs load.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>swqa_lan_udpv4</transport_id>
      <type>UDPv4</type>
      <maxInitialPeersRange>8</maxInitialPeersRange>
      <interfaces>
        <allowlist>
          <interface name="192.168.1.10"/>
          <interface name="192.168.1.20"/>
        </allowlist>
      </interfaces>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="swqa_lan_participant" is_default_profile="true">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>swqa_lan_udpv4</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>192.168.1.10</address></udpv4></locator>
          <locator><udpv4><address>192.168.1.20</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>

  <publisher profile_name="swqa_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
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
