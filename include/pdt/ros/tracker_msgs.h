// Message conversions of the pdt/Tracker nodelet (ROS side only; the core stays ROS-free).
#pragma once

#include <geometry_msgs/Quaternion.h>
#include <std_msgs/Header.h>

#include "pdt/DetectedPerson.h"
#include "pdt/TrackedPerson.h"
#include "pdt/core/tracker.h"

namespace pdt {
// Own namespace: other nodelets of the same library may have helpers of the same names.
namespace tracker_msgs {

double yawOf(const geometry_msgs::Quaternion& q);

geometry_msgs::Quaternion quaternionOfYaw(double yaw);

// The metric body size comes from the message's body_width / body_height; a detector that
// sends none gives a detection without size (the association then uses position only).
Detection toDetection(const DetectedPerson& m);

void fillTrackedPerson(TrackedPerson& out, const Track& t, const Eigen::Vector4d& x,
                       const Eigen::Matrix4d& P, double now);

}  // namespace tracker_msgs
}  // namespace pdt
