// rviz markers of the tracker's tracks (config/pdt.rviz shows them).
#pragma once

#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include <vector>

#include "pdt/core/tracker.h"

namespace pdt {
namespace tracker_msgs {

// DELETEALL first, then per track (ns, id = track id): body cylinder, id label, velocity
// arrow and the 2-sigma position covariance ellipse; colour by state.
visualization_msgs::MarkerArrayPtr trackMarkers(const std_msgs::Header& header,
                                              const std::vector<Track>& tracks);

}  // namespace tracker_msgs
}  // namespace pdt
