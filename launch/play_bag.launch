<!-- Replays a bag (a generated sequence or a real ISR bag) through the pipeline, with rviz:
       roslaunch pdt play_bag.launch bag:=out/demo/demo_eval.bag
     A relative bag path is relative to the shell's directory (roslaunch itself would run
     rosbag in ROS_HOME).
     rate: playback speed factor; rviz:=false for a headless run. -->
<launch>
  <arg name="bag"/>
  <arg name="bag_path"
       value="$(eval arg('bag') if arg('bag').startswith('/') else optenv('PWD', '.') + '/' + arg('bag'))"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="true"/>
  <arg name="segmentation_mode" default="robust"/>
  <param name="use_sim_time" value="true"/>

  <include file="$(find pdt)/launch/pdt.launch">
    <arg name="segmentation_mode" value="$(arg segmentation_mode)"/>
  </include>

  <node pkg="rosbag" type="play" name="player" required="true"
        args="--clock -d 2 -r $(arg rate) $(arg bag_path)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find pdt)/config/pdt.rviz"/>
</launch>
