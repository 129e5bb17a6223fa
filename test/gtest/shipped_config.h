// The shipped configuration, for tests on real frames: config/*.yaml loaded exactly as the
// offline runner loads them (loadPipelineConfig), so a test sees what users run. The one
// deviation, said where it is used: the Haar fallback runs in the caller's thread (the
// runner's default too) so that results are deterministic.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "pdt/config/pipeline_config.h"

namespace pdt_test {

// Repository root from this file's path (CMake compiles tests with absolute paths).
inline std::string repoDir() {
  const std::string here = __FILE__;
  return here.substr(0, here.rfind("/test/gtest/"));
}

inline pdt::PipelineConfig shippedConfig() {
  pdt::PipelineConfig c = pdt::loadPipelineConfig(repoDir() + "/config");
  c.detector.haar.asynchronous = false;
  return c;
}

}  // namespace pdt_test
