<library path="lib/libpdt_nodelets">
  <class name="pdt/Decompress" type="pdt::DecompressNodelet" base_class_type="nodelet::Nodelet">
    <description>sensor_msgs/CompressedImage (compressed jpeg/png or compressedDepth) to sensor_msgs/Image, for systems without image_transport's compressed plugins (Debian 12).</description>
  </class>
  <class name="pdt/DepthMetric" type="pdt::DepthMetricNodelet" base_class_type="nodelet::Nodelet">
    <description>Depth entry point: 16UC1/mono16 (mm) or 32FC1 (m) in, 32FC1 metres out, invalid pixels NaN.</description>
  </class>
  <class name="pdt/Segmentation" type="pdt::SegmentationNodelet" base_class_type="nodelet::Nodelet">
    <description>Depth segmentation (paper or robust mode): metric depth in, candidate 3D blobs and the working-resolution label image out.</description>
  </class>
  <class name="pdt/BlobFilter" type="pdt::BlobFilterNodelet" base_class_type="nodelet::Nodelet">
    <description>3D blob filter on human statistics with side-by-side splitting: accepted and rejected (with reason) blobs out.</description>
  </class>
  <class name="pdt/Detector" type="pdt::DetectorNodelet" base_class_type="nodelet::Nodelet">
    <description>Integrated detector's classifier layers: HOG on accepted blobs, asynchronous Haar upper-body fallback when HOG finds nobody; persons in base_link out.</description>
  </class>
  <class name="pdt/Tracker" type="pdt::TrackerNodelet" base_class_type="nodelet::Nodelet">
    <description>Multi-person Kalman tracker: detections (base_link) + odometry in, tracks in base_link and odom, markers, PoseArray and mbot_person_estimated_data out.</description>
  </class>
  <class name="pdt/LatencyBench" type="pdt::LatencyBenchNodelet" base_class_type="nodelet::Nodelet">
    <description>Benchmark tool, not a pipeline stage: replays a bag's camera frames and odometry inside the manager as a driver nodelet would (zero copy) and records when /pdt/detections and /pdt/tracks arrive per frame (scripts/bench_live_latency.py --in-manager).</description>
  </class>
</library>
