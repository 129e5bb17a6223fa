#include "pdt/ros/param_reader.h"

#include <stdexcept>

namespace pdt {

namespace {

XmlRpc::XmlRpcValue fetch(const ros::NodeHandle& nh, const std::string& key,
                          XmlRpc::XmlRpcValue::Type want) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(key, v)) return v;  // absent: invalid type, caller keeps its default
  // YAML "3" for a double key is an int on the parameter server; accept it.
  const bool int_for_double =
      want == XmlRpc::XmlRpcValue::TypeDouble && v.getType() == XmlRpc::XmlRpcValue::TypeInt;
  if (v.getType() != want && !int_for_double) {
    throw std::invalid_argument("parameter " + nh.resolveName(key) + " has the wrong type");
  }
  return v;
}

}  // namespace

void NodeHandleParams::get(const std::string& key, double& value) const {
  XmlRpc::XmlRpcValue v = fetch(nh_, key, XmlRpc::XmlRpcValue::TypeDouble);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) value = static_cast<int>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) value = static_cast<double>(v);
}
void NodeHandleParams::get(const std::string& key, int& value) const {
  XmlRpc::XmlRpcValue v = fetch(nh_, key, XmlRpc::XmlRpcValue::TypeInt);
  if (v.valid()) value = static_cast<int>(v);
}
void NodeHandleParams::get(const std::string& key, bool& value) const {
  XmlRpc::XmlRpcValue v = fetch(nh_, key, XmlRpc::XmlRpcValue::TypeBoolean);
  if (v.valid()) value = static_cast<bool>(v);
}
void NodeHandleParams::get(const std::string& key, std::string& value) const {
  XmlRpc::XmlRpcValue v = fetch(nh_, key, XmlRpc::XmlRpcValue::TypeString);
  if (v.valid()) value = static_cast<std::string>(v);
}

}  // namespace pdt
