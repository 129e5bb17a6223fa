// The parameter server as a ParamReader (pdt/config/param_reader.h): the nodelets read the
// same keys, with the same defaults, as the offline runner reads from config/*.yaml.
#pragma once

#include <ros/node_handle.h>

#include <string>

#include "pdt/config/param_reader.h"

namespace pdt {

class NodeHandleParams : public ParamReader {
 public:
  explicit NodeHandleParams(const ros::NodeHandle& nh) : nh_(nh) {}
  using ParamReader::get;
  void get(const std::string& key, double& value) const override;
  void get(const std::string& key, int& value) const override;
  void get(const std::string& key, bool& value) const override;
  void get(const std::string& key, std::string& value) const override;

 private:
  ros::NodeHandle nh_;
};

}  // namespace pdt
