<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>swqa_bringup</name>
  <version>0.1.0</version>
  <description>Scenario runner and analysis tools of the SWQA SIL bench.</description>
  <maintainer email="swqa-sil@example.com">swqa_sil developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>swqa_bag</exec_depend>
  <exec_depend>swqa_reference</exec_depend>
  <exec_depend>swqa_plant</exec_depend>
  <exec_depend>swqa_controller</exec_depend>
  <exec_depend>swqa_link</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>swqa_msgs</exec_depend>
  <exec_depend>swqa_core</exec_depend>
  <exec_depend>swqa_graph</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
