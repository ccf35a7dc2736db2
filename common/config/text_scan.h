#pragma once
// Where a position of a Protobuf text-format message is: the blocks
// (`name { ... }`) open there and the field being written. Tokenised as
// protobuf's own parser does (# comments, quoted strings), so braces inside
// comments and strings do not count. The config loader uses it to explain
// protobuf's parse errors.

#include <climits>
#include <string>
#include <vector>

namespace gp {

struct OpenBlock {
  std::string field;  // the name before the brace ("" when there is none)
  int line = 0;       // of the brace, 1-based
  int column = 0;     // 1-based
};

struct TextPlace {
  std::vector<OpenBlock> blocks;  // open at the position, outermost first
  // The last field name written before the position in the innermost open
  // block ("" right after its `{`).
  std::string field;
  int field_line = 0, field_column = 0;  // where that name is, 1-based (0: a block's name)
  std::string token;     // the token at the position; a '-' is joined to its number ("-3")
  bool at_name = false;  // the token is where a field name goes (and is one)
};

// Scans `text` up to the token at (line, column), both 0-based as protobuf
// reports them (a tab advances the column to the next multiple of 8).
TextPlace scan_text(const std::string& text, int line, int column);

// The state at the end of the text: `blocks` are the ones never closed.
inline TextPlace scan_to_end(const std::string& text) { return scan_text(text, INT_MAX, 0); }

}  // namespace gp
