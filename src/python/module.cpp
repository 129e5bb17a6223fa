// pdt._core: the detector and tracker for Python (python/pdt wraps it). ROS-free: it links
// pdt_core and pdt_config only, so `import pdt` needs no ROS environment.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>

#include "arrays.h"
#include "bindings.h"

#ifndef PDT_CONFIG_DIR
#error "PDT_CONFIG_DIR must name the package's config folder"
#endif

PYBIND11_MODULE(_core, m) {
  m.doc() = "pdt's C++ core (see the pdt package for the documented API)";
  m.attr("SHIPPED_CONFIG_DIR") = PDT_CONFIG_DIR;
  pdt::python::bindTypes(m);
  pdt::python::bindDetector(m);
  pdt::python::bindTracker(m);
  // Where the C++ side reads a BGR array from: the array's own buffer (tests check that no
  // copy is made).
  m.def("_bgr_view_address", [](const pybind11::array& bgr) {
    return reinterpret_cast<std::uintptr_t>(pdt::python::bgrView(bgr).data);
  });
}
