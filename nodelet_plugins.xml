<library path="lib/libpdt_nodelets">
  <class name="pdt/DepthMetric" type="pdt::DepthMetricNodelet" base_class_type="nodelet::Nodelet">
    <description>Depth entry point: 16UC1/mono16 (mm) or 32FC1 (m) in, 32FC1 metres out, invalid pixels NaN.</description>
  </class>
</library>
