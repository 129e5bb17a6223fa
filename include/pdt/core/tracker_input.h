// A detector's person as the tracker's input, for callers that hold both in one process
// (the Python module). The graph converts through pdt/DetectedPerson instead
// (tracker_msgs.h), and both give the tracker the same Detection.
#pragma once

#include "pdt/core/person_detector.h"
#include "pdt/core/track_types.h"

namespace pdt {

// The ground point's x, y; its covariance when it is a usable one (finite, positive
// variances; an unset dimension of 9999 or more leaves R to the sensor model); the body size
// when known; the 8x8 torso histogram when present.
Detection trackerInput(const PersonDetection& person);

}  // namespace pdt
