<!-- The pdt pipeline as zero-copy nodelets in one manager:
       DepthMetric -> Segmentation -> BlobFilter -> Detector -> Tracker
     Topic defaults are the ISR bags' names; remap with the args below for another robot.
     Outputs live under /pdt (see README); the tracker's ISR-layout estimate goes to
     /mbot_person_estimated_data where the dataset's own evaluator looks for it. -->
<launch>
  <arg name="manager" default="pdt_manager"/>
  <arg name="start_manager" default="true"/>
  <!-- e.g. "taskset -c 1" to pin the manager to one core (scripts/bench_live_latency.py) -->
  <arg name="manager_prefix" default=""/>
  <!-- A manager that dies (a crash in a driver's nodelet, the OOM killer) is started again
       by roslaunch, and the stage loaders with it: they exit when their manager's bond
       breaks and load into the new one. The tracks start afresh. -->
  <arg name="respawn" default="true"/>
  <arg name="rgb_topic" default="/mbot06/camera/rgb/image_raw"/>
  <arg name="depth_topic" default="/mbot06/camera/depth_registered/image_raw"/>
  <arg name="camera_info_topic" default="/mbot06/camera/depth_registered/camera_info"/>
  <arg name="odom_topic" default="/mbot06/odom"/>
  <arg name="estimate_topic" default="/mbot_person_estimated_data"/>
  <!-- paper | robust (config/segmentation.yaml documents both) -->
  <arg name="segmentation_mode" default="robust"/>
  <arg name="tracker" default="true"/>
  <!-- The driver streams compressed images only: decode rgb_topic/compressed and
       depth_topic/compressedDepth with pdt/Decompress (Debian 12 has no image_transport
       compressed plugins; on Noetic setting ~image_transport works too). -->
  <arg name="compressed" default="false"/>
  <arg name="rgb_input" value="$(eval '/pdt/rgb_decoded' if arg('compressed') else arg('rgb_topic'))"/>
  <arg name="depth_input" value="$(eval '/pdt/depth_decoded' if arg('compressed') else arg('depth_topic'))"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="screen" launch-prefix="$(arg manager_prefix)"
        respawn="$(arg respawn)" respawn_delay="1"/>

  <group ns="pdt">
    <group if="$(arg compressed)">
      <node pkg="nodelet" type="nodelet" name="decompress_rgb"
            args="load pdt/Decompress /$(arg manager)" output="screen"
            respawn="$(arg respawn)" respawn_delay="2">
        <remap from="in" to="$(arg rgb_topic)/compressed"/>
        <remap from="out" to="/pdt/rgb_decoded"/>
      </node>
      <node pkg="nodelet" type="nodelet" name="decompress_depth"
            args="load pdt/Decompress /$(arg manager)" output="screen"
            respawn="$(arg respawn)" respawn_delay="2">
        <remap from="in" to="$(arg depth_topic)/compressedDepth"/>
        <remap from="out" to="/pdt/depth_decoded"/>
      </node>
    </group>

    <node pkg="nodelet" type="nodelet" name="depth_metric"
          args="load pdt/DepthMetric /$(arg manager)" output="screen"
          respawn="$(arg respawn)" respawn_delay="2">
      <rosparam command="load" file="$(find pdt)/config/depth_metric.yaml"/>
      <remap from="depth" to="$(arg depth_input)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="segmentation"
          args="load pdt/Segmentation /$(arg manager)" output="screen"
          respawn="$(arg respawn)" respawn_delay="2">
      <rosparam command="load" file="$(find pdt)/config/camera.yaml"/>
      <rosparam command="load" file="$(find pdt)/config/depth_metric.yaml"/>
      <rosparam command="load" file="$(find pdt)/config/segmentation.yaml"/>
      <!-- wired to /pdt/depth_metric below: its pixels are used as they are -->
      <param name="depth_is_metric" value="true"/>
      <param name="mode" value="$(arg segmentation_mode)"/>
      <remap from="depth" to="depth_metric"/>
      <remap from="camera_info" to="$(arg camera_info_topic)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="blob_filter"
          args="load pdt/BlobFilter /$(arg manager)" output="screen"
          respawn="$(arg respawn)" respawn_delay="2">
      <rosparam command="load" file="$(find pdt)/config/camera.yaml"/>
      <rosparam command="load" file="$(find pdt)/config/depth_metric.yaml"/>
      <rosparam command="load" file="$(find pdt)/config/blob_filter.yaml"/>
      <param name="depth_is_metric" value="true"/>
      <remap from="depth" to="depth_metric"/>
      <remap from="camera_info" to="$(arg camera_info_topic)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="detector"
          args="load pdt/Detector /$(arg manager)" output="screen"
          respawn="$(arg respawn)" respawn_delay="2">
      <rosparam command="load" file="$(find pdt)/config/camera.yaml"/>
      <rosparam command="load" file="$(find pdt)/config/depth_metric.yaml"/>
      <rosparam command="load" file="$(find pdt)/config/person_detector.yaml"/>
      <param name="depth_is_metric" value="true"/>
      <remap from="rgb" to="$(arg rgb_input)"/>
      <remap from="depth" to="depth_metric"/>
      <remap from="camera_info" to="$(arg camera_info_topic)"/>
    </node>

    <node if="$(arg tracker)" pkg="nodelet" type="nodelet" name="tracker"
          args="load pdt/Tracker /$(arg manager)" output="screen"
          respawn="$(arg respawn)" respawn_delay="2">
      <rosparam command="load" file="$(find pdt)/config/tracker.yaml"/>
      <remap from="odom" to="$(arg odom_topic)"/>
      <remap from="mbot_person_estimated_data" to="$(arg estimate_topic)"/>
    </node>
  </group>
</launch>
