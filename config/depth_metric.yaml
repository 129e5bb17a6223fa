# pdt/DepthMetric: converts the raw depth image to 32FC1 metres with invalid pixels = NaN.
# Inputs:  depth (sensor_msgs/Image, 16UC1/mono16 mm or 32FC1 m); remapped in the launch file.
# Outputs: depth_metric (sensor_msgs/Image, 32FC1 m, same header as the input).

# Nearest depth kept, metres (default 0.5: the Kinect v1 gives no reliable reading nearer).
min_depth: 0.5
# Farthest depth kept, metres (default 8.0: beyond it the Kinect's depth step is > 0.3 m).
max_depth: 8.0
# Graph only: subscribe the inputs even while nobody listens to this stage's outputs
# (default false: a stage nobody listens to costs nothing; the tracker always listens, so in
# the shipped graph every stage runs for every frame).
always_on: false
# Graph only: image_transport of the depth subscription (default raw). Noetic's
# compressedDepth plugin works here; Debian 12 packages none, so there use pdt/Decompress
# (launch/pdt.launch compressed:=true) and keep raw.
image_transport: raw
