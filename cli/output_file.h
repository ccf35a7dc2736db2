#pragma once
// Files a command writes where a flag says (--out, --json): checked before
// the work starts, written atomically at the end, so an earlier file
// survives any failure. A path that cannot be written is bad input: an
// InputError naming the path and the flag.

#include <string>
#include <string_view>

namespace gp::cli {

void check_output(const std::string& path, const std::string& flag = "--out");
void write_output(const std::string& path, std::string_view data,
                  const std::string& flag = "--out");

}  // namespace gp::cli
