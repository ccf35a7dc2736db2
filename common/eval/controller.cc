#include "eval/controller.h"

#include "eval/random_controller.h"
#include "util/input_error.h"

namespace gp {

std::string known_methods() { return "random"; }

std::unique_ptr<Controller> make_controller(const std::string& method,
                                            const MethodOptions& /*options*/) {
  if (method == "random") return std::make_unique<RandomController>();
  throw InputError("--method", 0,
                   "unknown method '" + method + "' (known: " + known_methods() + ")");
}

}  // namespace gp
