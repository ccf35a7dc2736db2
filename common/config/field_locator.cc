#include "config/field_locator.h"

#include <google/protobuf/io/tokenizer.h>

#include <sstream>

#include "config/parse_error.h"
#include "util/input_error.h"

namespace gp {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::TextFormat;

// Keeps protobuf's first syntax error (0-based line and column, as reported).
class FirstErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (seen_) return;
    seen_ = true;
    line_ = line;
    column_ = column;
    message_ = message;
  }
  bool seen() const { return seen_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  bool seen_ = false;
  int line_ = 0, column_ = 0;
  std::string message_;
};

}  // namespace

FieldLocator::FieldLocator(std::string file, const Descriptor& root)
    : file_(std::move(file)), root_(&root), tree_(std::make_unique<TextFormat::ParseInfoTree>()) {}

FieldLocator FieldLocator::parse(const std::string& text, const std::string& file,
                                 google::protobuf::Message& config) {
  FieldLocator loc(file, *config.GetDescriptor());
  TextFormat::Parser parser;
  FirstErrorCollector errors;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(loc.tree_.get());
  if (!parser.ParseFromString(text, &config)) {
    if (!errors.seen()) throw InputError(file, 0, "cannot parse");
    const ConfigParseError e =
        explain_parse_error(text, *loc.root_, errors.line(), errors.column(), errors.message());
    throw InputError(file, e.line, e.column, e.reason);
  }
  return loc;
}

int FieldLocator::line(const std::string& path) const {
  const Descriptor* d = root_;
  const TextFormat::ParseInfoTree* tree = tree_.get();
  int best = 0;
  std::istringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    const FieldDescriptor* f = d ? d->FindFieldByName(part) : nullptr;
    if (!f || !tree) break;
    const int index = f->is_repeated() ? 0 : -1;
    const auto loc = tree->GetLocation(f, index);
    if (loc.line < 0) break;
    best = loc.line + 1;
    if (f->type() != FieldDescriptor::TYPE_MESSAGE) break;
    tree = tree->GetTreeForNested(f, index);
    d = f->message_type();
  }
  return best;
}

void FieldLocator::fail(const std::string& path, const std::string& reason) const {
  throw InputError(file_, line(path), path + ": " + reason);
}

}  // namespace gp
