<?xml version="1.0"?>
<package format="3">
  <name>pdt</name>
  <version>0.1.0</version>
  <description>
    Person detection and tracking for domestic service robots from an onboard RGB-D camera
    and wheel odometry: light-robust depth segmentation, a 3D blob filter on human
    statistics, HOG + SVM on the surviving blobs with a Haar upper-body fallback, and a
    multi-person Kalman tracker with odometry ego-motion compensation. Includes a synthetic
    generator of ISR-layout RGB-D bags with exact ground truth.
  </description>
  <maintainer email="pdt@example.org">pdt maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>message_filters</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>rosbag</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>libopencv-dev</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <!-- the Python module (pdt._core) and the bag check's own chunk decompression -->
  <build_depend>pybind11-dev</build_depend>
  <build_depend>python3-dev</build_depend>
  <depend>roslz4</depend>
  <depend>bzip2</depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- scripts/: synthetic data, training, evaluation, plots -->
  <exec_depend>rviz</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>genpy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <!-- PyPI-only packages (numba, rosbags, motmetrics, ...) are pinned in
       requirements/requirements.txt and installed into a venv by scripts/setup.sh -->

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>libpcl-all-dev</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
