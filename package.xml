<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>taskalloc_ros</name>
  <version>0.1.0</version>
  <description>Tuci and Raberin's task-allocation swarm experiment on ROS 2: simulator, evolved controllers, evolution manager and analysis.</description>
  <maintainer email="taskalloc@example.org">taskalloc_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>taskalloc_msgs</exec_depend>

  <!-- Python packages with a rosdep key; setup.py's PYTHON_DEPENDENCIES maps them to pip
       names, and also lists the pip-only ones (numba, pymoo, mcap, mcap-ros2-support). -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-pil</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
