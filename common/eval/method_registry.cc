#include "eval/method_registry.h"

#include <stdexcept>

namespace gp {

void MethodRegistry::add(MethodInfo method) {
  if (find(method.name)) throw std::logic_error("method '" + method.name + "' registered twice");
  methods_.push_back(std::move(method));
}

const MethodInfo* MethodRegistry::find(const std::string& name) const {
  for (const MethodInfo& m : methods_)
    if (m.name == name) return &m;
  return nullptr;
}

std::string MethodRegistry::names() const {
  std::string out;
  for (const MethodInfo& m : methods_) out += (out.empty() ? "" : ", ") + m.name;
  return out;
}

}  // namespace gp
