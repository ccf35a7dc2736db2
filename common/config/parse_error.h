#pragma once
// Turns the first error protobuf's text-format parser reports on a run
// config into one that teaches: an unknown field gets "did you mean ...?"
// (the nearest field valid at that place, or the section that has a field
// of that name), a negative or too large count gets the field's allowed
// range, a `{` never closed is pointed at where it was opened, and a `}`
// that closes nothing is named. Other messages are protobuf's own, prefixed
// with the field they are about.

#include <google/protobuf/descriptor.h>

#include <string>

namespace gp {

struct ConfigParseError {
  int line = 0;    // 1-based; 0 = the file as a whole
  int column = 0;  // 1-based; 0 = none
  std::string reason;
};

// `line` and `column` are protobuf's (0-based); `root` the message type of
// the whole text.
ConfigParseError explain_parse_error(const std::string& text,
                                     const google::protobuf::Descriptor& root, int line, int column,
                                     const std::string& message);

}  // namespace gp
