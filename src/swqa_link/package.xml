<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>swqa_link</name>
  <version>0.1.0</version>
  <description>Link emulation of the SWQA SIL bench: a relay that delays, loses and reorders the messages of one topic.</description>
  <maintainer email="swqa-sil@example.com">swqa_sil developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>swqa_msgs</exec_depend>
  <exec_depend>swqa_core</exec_depend>
  <exec_depend>swqa_graph</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
