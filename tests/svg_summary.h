#pragma once
// What an SVG written by `graphprox render` holds, read by an XML parser
// (tests/svg_summary.py with Python's ElementTree), for the command-line tests.

#include <gtest/gtest.h>

#include <string>

#include "json_reader.h"
#include "run_command.h"

namespace gp::test {

// The summary as JSON; fails the test (and returns an empty object) when the
// file is not well-formed XML.
inline Json svg_summary(const std::string& svg_path) {
  const RunResult r = run_command(
      {"/usr/bin/python3", std::string(GRAPHPROX_SOURCE_DIR) + "/tests/svg_summary.py", svg_path},
      /*with_stderr=*/false);
  if (r.status != 0) {
    ADD_FAILURE() << svg_path << " is not well-formed XML (svg_summary.py exit " << r.status << ")";
    return parse_json("{}");
  }
  return parse_json(r.output);
}

}  // namespace gp::test
