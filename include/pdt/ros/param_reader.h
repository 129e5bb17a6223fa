// One way to read a stage's parameters, from the ROS parameter server (nodelets) or from
// the stage's YAML files directly (the offline runner, which runs without a master), so
// both read the same keys with the same defaults. Nested keys are written "a/b".
#pragma once

#include <ros/node_handle.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace pdt {

class ParamReader {
 public:
  virtual ~ParamReader() = default;
  // Each get leaves `value` unchanged (the default) when the key is absent; a present key
  // of the wrong type throws std::invalid_argument naming the key.
  virtual void get(const std::string& key, double& value) const = 0;
  virtual void get(const std::string& key, int& value) const = 0;
  virtual void get(const std::string& key, bool& value) const = 0;
  virtual void get(const std::string& key, std::string& value) const = 0;
  void get(const std::string& key, float& value) const;
};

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

// Keys from several YAML files, later files overriding earlier ones key by key.
class YamlParams : public ParamReader {
 public:
  // Throws std::runtime_error naming the file when one cannot be read or parsed.
  explicit YamlParams(const std::vector<std::string>& files);
  using ParamReader::get;
  void get(const std::string& key, double& value) const override;
  void get(const std::string& key, int& value) const override;
  void get(const std::string& key, bool& value) const override;
  void get(const std::string& key, std::string& value) const override;

 private:
  template <typename T>
  void read(const std::string& key, T& value) const;
  std::vector<YAML::Node> roots_;  // newest last
};

}  // namespace pdt
