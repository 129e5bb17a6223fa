// A stage nobody listens to costs nothing: its inputs are subscribed only while one of its
// outputs has a subscriber (in the manager or outside), unless `always_on` keeps them. The
// tracker subscribes the detections for good, so in the shipped graph every stage upstream
// of it runs for every frame; with tracker:=false and nobody on /pdt/detections, none does.
#pragma once

#include <ros/publisher.h>
#include <ros/single_subscriber_publisher.h>

#include <functional>
#include <mutex>
#include <utility>
#include <vector>

namespace pdt {

class LazySubscription {
 public:
  void init(bool always_on, std::function<void()> subscribe, std::function<void()> unsubscribe) {
    always_on_ = always_on;
    subscribe_ = std::move(subscribe);
    unsubscribe_ = std::move(unsubscribe);
  }

  // For NodeHandle::advertise's connect and disconnect callbacks.
  ros::SubscriberStatusCallback statusCallback() {
    return [this](const ros::SingleSubscriberPublisher&) { update(); };
  }

  // Call once the outputs are advertised (with their addresses, which must stay valid).
  void watch(std::vector<const ros::Publisher*> outputs) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      outputs_ = std::move(outputs);
    }
    update();
  }

  void update() {
    std::lock_guard<std::mutex> lock(mutex_);
    bool wanted = always_on_;
    for (const ros::Publisher* p : outputs_) wanted = wanted || p->getNumSubscribers() > 0;
    if (wanted && !subscribed_) {
      subscribe_();
    } else if (!wanted && subscribed_) {
      unsubscribe_();
    }
    subscribed_ = wanted;
  }

  bool subscribed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return subscribed_;
  }

 private:
  std::mutex mutex_;
  bool always_on_ = false;
  bool subscribed_ = false;
  std::function<void()> subscribe_, unsubscribe_;
  std::vector<const ros::Publisher*> outputs_;
};

}  // namespace pdt
