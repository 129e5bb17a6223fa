// The runner's bag input (src/tools/bag_input.cpp) on arbitrary files: open, select the
// topics, pair the stamps, read odometry and tf, and hand out every frame. Seeded with a
// small valid bag (scripts/fuzz.sh writes it), so mutations keep most of its structure.
// An exception is the documented failure (the runner prints it and exits 2); a crash, a
// sanitizer report or a violated invariant is a finding.
#include <ros/time.h>
#include <rosbag/bag.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "../../src/tools/bag_input.h"
#include "pdt/core/odometry_history.h"
#include "fuzz_common.h"

using namespace pdt;

// rosbag loads its encryptor plugin through class_loader on every open and unloads it on
// close: a dlopen and a dlclose per input were two thirds of an execution, and slowed the
// campaign as the process aged. One bag kept open holds the plugin for the whole process.
static rosbag::Bag& pluginKeeper() {
  static rosbag::Bag bag;
  return bag;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ros::Time::init();
  char name[] = "/tmp/pdt_fuzz_keeper_XXXXXX";
  const int fd = mkstemp(name);
  if (fd >= 0) close(fd);
  pluginKeeper().open(name, rosbag::bagmode::Write);
  std::remove(name);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = [] {
    char name[] = "/tmp/pdt_fuzz_bag_XXXXXX";
    const int fd = mkstemp(name);
    if (fd >= 0) close(fd);
    return std::string(name);
  }();
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    BagInput input(path, BagInputOptions{});
    if (!input.problem().empty()) return 0;
    OdometryHistory odometry(OdometryHistoryParams{0.5, 1.0, 1e9});
    input.loadOdometry(odometry);
    input.loadStaticTransforms();
    std::size_t frames = 0;
    input.forEachFrame([&](const RgbdFrame& frame) {
      PDT_FUZZ_CHECK(frame.depth && frame.rgb);
      ++frames;
      return true;
    });
    PDT_FUZZ_CHECK(frames <= input.pairs());
  } catch (const std::exception&) {
    // "cannot open / read bag ..." (and std::bad_alloc for a record length past any
    // memory): the runner reports these and exits 2
  }
  return 0;
}
