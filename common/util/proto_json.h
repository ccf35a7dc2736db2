#pragma once
// Any Protobuf message as JSON, for the status line of `graphprox monitor
// --json` and the learner's metrics log. Unlike Protobuf's own JSON printer
// this writes 64-bit integers as numbers (not strings), every scalar field
// even when it holds its default (a plot wants a 0, not a missing key), maps
// as objects, enums by name and bytes as their length.

#include <google/protobuf/message.h>

#include <string>

#include "util/json_writer.h"

namespace gp {

void write_proto_json(const google::protobuf::Message& message, JsonWriter& out);

// One line, no indentation.
std::string proto_to_json_line(const google::protobuf::Message& message);

}  // namespace gp
