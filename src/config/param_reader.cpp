#include "pdt/config/param_reader.h"

#include <sstream>
#include <stdexcept>

namespace pdt {

void ParamReader::get(const std::string& key, float& value) const {
  double v = value;
  get(key, v);
  value = static_cast<float>(v);
}

YamlParams::YamlParams(const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    try {
      roots_.push_back(YAML::LoadFile(f));
    } catch (const YAML::Exception& e) {
      throw std::runtime_error("cannot read parameter file " + f + ": " + e.what());
    }
  }
}

template <typename T>
void YamlParams::read(const std::string& key, T& value) const {
  for (auto root = roots_.rbegin(); root != roots_.rend(); ++root) {
    YAML::Node node = YAML::Clone(*root);
    std::stringstream path(key);
    std::string part;
    bool found = true;
    while (std::getline(path, part, '/')) {
      if (!node.IsMap() || !node[part]) {
        found = false;
        break;
      }
      node = node[part];
    }
    if (!found) continue;
    try {
      value = node.as<T>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument("parameter " + key + " has the wrong type");
    }
    return;
  }
}

void YamlParams::get(const std::string& key, double& value) const { read(key, value); }
void YamlParams::get(const std::string& key, int& value) const { read(key, value); }
void YamlParams::get(const std::string& key, bool& value) const { read(key, value); }
void YamlParams::get(const std::string& key, std::string& value) const { read(key, value); }

}  // namespace pdt
