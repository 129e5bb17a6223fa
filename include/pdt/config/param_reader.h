// One way to read a stage's parameters, from the ROS parameter server (the nodelets:
// pdt/ros/param_reader.h) or from the stage's YAML files directly (the offline runner, the
// Python module), so all read the same keys with the same defaults. Nested keys are "a/b".
// ROS-free: the Python module links this without roscpp.
#pragma once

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
