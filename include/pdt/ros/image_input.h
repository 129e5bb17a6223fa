// The stages' image subscriptions go through image_transport, so a robot that streams
// compressed images only sets the stage's `image_transport` parameter (Noetic's plugins).
// Debian 12 packages no compressed plugins: there a missing transport falls back to raw
// with an error saying to decode with the pdt/Decompress nodelet instead.
#pragma once

#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include <exception>
#include <string>

namespace pdt {

template <typename T>
image_transport::Subscriber subscribeImage(image_transport::ImageTransport& it,
                                           const std::string& topic, const ros::NodeHandle& pnh,
                                           void (T::*callback)(const sensor_msgs::ImageConstPtr&),
                                           T* obj) {
  // Reads ~image_transport (default raw).
  const image_transport::TransportHints hints("raw", ros::TransportHints(), pnh);
  try {
    return it.subscribe(topic, 5, callback, obj, hints);
  } catch (const std::exception& e) {
    ROS_ERROR("%s: image_transport '%s' is not available here (%s); subscribing raw. Debian "
              "packages no compressed plugins: decode with the pdt/Decompress nodelet "
              "(launch/pdt.launch compressed:=true).",
              pnh.getNamespace().c_str(), hints.getTransport().c_str(), e.what());
    return it.subscribe(topic, 5, callback, obj, image_transport::TransportHints("raw"));
  }
}

}  // namespace pdt
