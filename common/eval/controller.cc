#include "eval/controller.h"

#include "eval/classical_methods.h"
#include "util/input_error.h"

namespace gp {

std::unique_ptr<Controller> make_controller(const std::string& method,
                                            const MethodOptions& options) {
  static const MethodRegistry classical = [] {
    MethodRegistry r;
    register_classical_methods(r);
    return r;
  }();
  const MethodInfo* info = classical.find(method);
  if (!info) {
    throw InputError("--method", 0,
                     "unknown method '" + method + "' (known: " + classical.names() + ")");
  }
  MethodRequest request;
  request.method = method;
  request.options = options;
  return info->make(request);
}

}  // namespace gp
