#pragma once
// Files that are either wholly the old version or wholly the new one, even if
// the process is killed mid-write: checkpoints, exported policies.

#include <string>
#include <string_view>

namespace gp {

// Writes `data` to a temporary file beside `path`, flushes it to disk, renames
// it over `path` and flushes the folder. Throws std::runtime_error naming the
// path and the system error; the temporary file is removed on failure.
void write_file_atomically(const std::string& path, std::string_view data);

// Throws std::runtime_error naming the path when write_file_atomically(path)
// could not create its temporary file there (a missing or read-only folder).
// Leaves an existing file at `path` untouched: long jobs check their output
// up front and replace it only at the end.
void check_can_write(const std::string& path);

// The whole file; throws std::runtime_error naming the path when it cannot be
// read.
std::string read_file(const std::string& path);

}  // namespace gp
