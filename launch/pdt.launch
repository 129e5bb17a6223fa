<!-- The pdt pipeline in one nodelet manager. Topic defaults are the ISR bags' names; remap
     with the args below for another robot. -->
<launch>
  <arg name="manager" default="pdt_manager"/>
  <arg name="depth_topic" default="/mbot06/camera/depth_registered/image_raw"/>
  <arg name="output_ns" default="pdt"/>
  <arg name="start_manager" default="true"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="screen"/>

  <group ns="$(arg output_ns)">
    <node pkg="nodelet" type="nodelet" name="depth_metric"
          args="load pdt/DepthMetric /$(arg manager)" output="screen">
      <rosparam command="load" file="$(find pdt)/config/depth_metric.yaml"/>
      <remap from="depth" to="$(arg depth_topic)"/>
    </node>
  </group>
</launch>
