#include "arrays.h"

#include <sstream>
#include <string>

namespace py = pybind11;

namespace pdt {
namespace python {

namespace {

std::string describe(const py::array& a) {
  std::ostringstream s;
  s << "an array of dtype " << py::str(a.dtype()).cast<std::string>() << " and shape (";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")") << " with strides (";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.strides(i);
  s << ")";
  return s.str();
}

[[noreturn]] void fail(const std::string& what, const std::string& expected,
                       const py::array& a) {
  throw py::value_error(what + ": expected " + expected + ", got " + describe(a));
}

// cv::Mat needs packed elements within a row and a row stride that is a whole number of
// bytes >= the row's width; a view with a negative or element-skipping stride (a[:, ::2],
// a[..., ::-1]) needs np.ascontiguousarray first.
void checkRows(const std::string& what, const std::string& expected, const py::array& a,
               py::ssize_t pixel_bytes) {
  if (a.shape(0) == 0 || a.shape(1) == 0) fail(what, expected + " of non-zero size", a);
  const py::ssize_t elem = a.itemsize();
  const bool packed = a.strides(1) == pixel_bytes && (a.ndim() == 2 || a.strides(2) == elem) &&
                      a.strides(0) >= a.shape(1) * pixel_bytes;
  if (!packed) fail(what, expected + " with packed rows (use np.ascontiguousarray)", a);
}

}  // namespace

cv::Mat bgrView(const py::array& bgr) {
  const std::string expected = "an HxWx3 uint8 BGR image";
  if (bgr.ndim() != 3 || bgr.shape(2) != 3 || !bgr.dtype().is(py::dtype::of<uint8_t>())) {
    fail("bgr", expected, bgr);
  }
  checkRows("bgr", expected, bgr, 3);
  return cv::Mat(static_cast<int>(bgr.shape(0)), static_cast<int>(bgr.shape(1)), CV_8UC3,
                 const_cast<void*>(bgr.data()), static_cast<size_t>(bgr.strides(0)));
}

cv::Mat depthView(const py::array& depth, DepthEncoding& encoding) {
  const std::string expected = "an HxW uint16 (millimetres) or float32 (metres) depth image";
  int type = -1;
  if (depth.dtype().is(py::dtype::of<uint16_t>())) {
    type = CV_16UC1;
    encoding = DepthEncoding::kMillimeters16;
  } else if (depth.dtype().is(py::dtype::of<float>())) {
    type = CV_32FC1;
    encoding = DepthEncoding::kMeters32;
  }
  if (depth.ndim() != 2 || type < 0) fail("depth", expected, depth);
  checkRows("depth", expected, depth, depth.itemsize());
  return cv::Mat(static_cast<int>(depth.shape(0)), static_cast<int>(depth.shape(1)), type,
                 const_cast<void*>(depth.data()), static_cast<size_t>(depth.strides(0)));
}

}  // namespace python
}  // namespace pdt
