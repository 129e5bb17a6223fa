// pdt/Decompress: sensor_msgs/CompressedImage (image_transport's compressed or
// compressedDepth format) -> sensor_msgs/Image, for Debian 12, which packages no compressed
// image_transport plugins. `in` is the driver's .../compressed or .../compressedDepth topic,
// `out` the raw image the pipeline subscribes; launch/pdt.launch compressed:=true wires two.
#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <exception>

#include "pdt/ros/decompress.h"
#include "pdt/ros/lazy_subscription.h"
#include "pdt/ros/stage_diagnostics.h"

namespace pdt {

class DecompressNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    bool always_on = false;
    pnh.param("always_on", always_on, always_on);
    diag_.init(nh, pnh, getName(), "decompress");
    lazy_.init(
        always_on, [this, &nh] { sub_ = nh.subscribe("in", 5, &DecompressNodelet::onImage, this); },
        [this] { sub_.shutdown(); });
    pub_ = nh.advertise<sensor_msgs::Image>("out", 5, lazy_.statusCallback(),
                                            lazy_.statusCallback());
    lazy_.watch({&pub_});
  }

  void onImage(const sensor_msgs::CompressedImageConstPtr& msg) {
    try {
      diag_.frame("does not decode", [&] { pub_.publish(decompress(*msg)); });
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "compressed image on %s skipped: %s", sub_.getTopic().c_str(),
                             e.what());
    }
  }

  StageDiagnostics diag_;
  LazySubscription lazy_;  // before the publisher whose callbacks use it
  ros::Subscriber sub_;
  ros::Publisher pub_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::DecompressNodelet, nodelet::Nodelet)
