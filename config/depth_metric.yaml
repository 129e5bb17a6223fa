# pdt/DepthMetric: converts the raw depth image to 32FC1 metres with invalid pixels = NaN.
# Inputs:  depth (sensor_msgs/Image, 16UC1/mono16 mm or 32FC1 m); remapped in the launch file.
# Outputs: depth_metric (sensor_msgs/Image, 32FC1 m, same header as the input).

# Nearest depth kept, metres (default 0.5: the Kinect v1 gives no reliable reading nearer).
min_depth: 0.5
# Farthest depth kept, metres (default 8.0: beyond it the Kinect's depth step is > 0.3 m).
max_depth: 8.0
