#pragma once
// The tests read what the binaries write with the project's own JSON reader.

#include "util/json_reader.h"

namespace gp::test {

using gp::Json;
using gp::parse_json;

}  // namespace gp::test
