"""The project's Fast DDS profiles are valid, Fast DDS loads them, and they say what the
design notes say (a profile Fast DDS cannot parse is ignored with a line on stderr, and
the graph then runs on Fast DDS's defaults without anyone noticing)."""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NS = {"p": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
PROFILES = ["config/fastdds.xml", "config/fastdds_player.xml", "config/lan/fastdds_lan.xml"]


def heartbeat_ms(path):
    period = ET.parse(path).find(".//p:publisher/p:times/p:heartbeatPeriod", NS)
    return int(period.find("p:sec", NS).text) * 1e3 + int(period.find("p:nanosec", NS).text) / 1e6


@pytest.mark.parametrize("profile", PROFILES)
def test_fast_dds_loads_the_profile(profile, domain):
    ET.parse(ROOT / profile)                       # well-formed XML
    env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=str(ROOT / profile),
               ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    code = ("import rclpy; from rclpy.node import Node; rclpy.init(); n = Node('profile_probe');"
            "p = n.create_publisher(__import__('std_msgs.msg', fromlist=['Bool']).Bool, '/x', 1);"
            "n.destroy_node(); rclpy.shutdown(); print('up')")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=60)
    assert proc.returncode == 0 and "up" in proc.stdout, proc.stderr
    assert "Error" not in proc.stderr and "XMLPARSER" not in proc.stderr, proc.stderr


def test_heartbeats_are_what_the_notes_say():
    assert heartbeat_ms(ROOT / "config/fastdds.xml") == 100.0       # the graph
    assert heartbeat_ms(ROOT / "config/fastdds_player.xml") == 1.0  # the player's lock-step
    assert heartbeat_ms(ROOT / "config/lan/fastdds_lan.xml") == 100.0
