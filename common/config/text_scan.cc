#include "config/text_scan.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

namespace gp {
namespace {

using google::protobuf::io::Tokenizer;

// Tokenizer errors (an unterminated string, ...) are protobuf's parser's to report.
class IgnoreErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
};

bool is(const Tokenizer::Token& t, const char* symbol) {
  return t.type == Tokenizer::TYPE_SYMBOL && t.text == symbol;
}

}  // namespace

TextPlace scan_text(const std::string& text, int line, int column) {
  google::protobuf::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  IgnoreErrors errors;
  Tokenizer tokens(&input, &errors);
  tokens.set_comment_style(Tokenizer::SH_COMMENT_STYLE);
  tokens.set_require_space_after_number(false);
  tokens.set_allow_multiline_strings(true);

  // What the next token is expected to be: a field name, ':' or '{' after
  // one, or a value after ':'.
  enum class Expect { kName, kAfterName, kValue } expect = Expect::kName;
  TextPlace place;
  std::string name;  // of the field being written
  while (tokens.Next()) {
    const Tokenizer::Token& t = tokens.current();
    if (t.line > line || (t.line == line && t.column >= column)) {
      place.token = t.text;
      place.at_name = expect == Expect::kName && t.type == Tokenizer::TYPE_IDENTIFIER;
      if (is(t, "-") && tokens.Next()) place.token += tokens.current().text;
      break;
    }
    if (is(t, "{") || is(t, "<")) {
      place.blocks.push_back({expect == Expect::kName ? "" : name, t.line + 1, t.column + 1});
      place.field.clear();
      place.field_line = place.field_column = 0;
      expect = Expect::kName;
    } else if (is(t, "}") || is(t, ">")) {
      if (!place.blocks.empty()) {
        place.field = place.blocks.back().field;  // the block just written
        place.field_line = place.field_column = 0;
        place.blocks.pop_back();
      }
      expect = Expect::kName;
    } else if (expect == Expect::kName && t.type == Tokenizer::TYPE_IDENTIFIER) {
      name = t.text;
      place.field = name;
      place.field_line = t.line + 1;
      place.field_column = t.column + 1;
      expect = Expect::kAfterName;
    } else if (expect == Expect::kAfterName && is(t, ":")) {
      expect = Expect::kValue;
    } else if (expect == Expect::kValue && is(t, "-")) {
      // the sign of the value that follows
    } else if (expect == Expect::kValue || expect == Expect::kAfterName) {
      expect = Expect::kName;  // the value (or what stands for it in a broken line)
    }
  }
  return place;
}

}  // namespace gp
