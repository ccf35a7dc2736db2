#pragma once
// Where each field of a text-format config was written, so that the check of
// a section names the line of a bad value ("x.textproto:7: sim.max_steps:
// must be in 1..1000000, got 0"). Parsing goes through here too: a syntax
// error becomes protobuf's first error, explained (config/parse_error.h).

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <memory>
#include <string>

namespace gp {

class FieldLocator {
 public:
  // Parses `text` into `config`, remembering where each field was written.
  // Throws InputError naming `file`, the line and column of a syntax error.
  static FieldLocator parse(const std::string& text, const std::string& file,
                            google::protobuf::Message& config);

  // 1-based line of the deepest part of the dotted `path` ("sim.max_steps")
  // that was written; 0 if none.
  int line(const std::string& path) const;

  // Throws InputError(file, line(path), "path: reason").
  [[noreturn]] void fail(const std::string& path, const std::string& reason) const;

 private:
  FieldLocator(std::string file, const google::protobuf::Descriptor& root);

  std::string file_;
  const google::protobuf::Descriptor* root_;
  std::unique_ptr<google::protobuf::TextFormat::ParseInfoTree> tree_;
};

}  // namespace gp
