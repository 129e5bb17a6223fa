// numpy arrays as cv::Mat headers over the same memory (no copy), with a ValueError that
// says what was expected whenever the layout does not allow that.
#pragma once

#include <pybind11/numpy.h>

#include <opencv2/core.hpp>

#include "pdt/core/depth_traits.h"

namespace pdt {
namespace python {

// HxWx3 uint8, pixels packed (strides 3 and 1; any row stride): a CV_8UC3 header.
cv::Mat bgrView(const pybind11::array& bgr);

// HxW uint16 millimetres or float32 metres (`encoding` says which), packed in each row.
cv::Mat depthView(const pybind11::array& depth, DepthEncoding& encoding);

}  // namespace python
}  // namespace pdt
