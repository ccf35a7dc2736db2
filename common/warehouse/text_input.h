#pragma once
// Line-by-line reading of the text formats under warehouse/ (MovingAI maps
// and scenarios, goal-cell and task files, Robot Runners agents and tasks).

#include <fstream>
#include <istream>
#include <string>

namespace gp {

// Throws InputError(path) naming the system's reason.
std::ifstream open_for_reading(const std::string& path);

// getline that counts lines and drops a trailing '\r' (files written on Windows).
bool read_line(std::istream& in, std::string& line, int& line_no);

// Whole-string decimal parses; false on anything else (signs, spaces, overflow).
bool parse_int(const std::string& s, int& out);
bool parse_double(const std::string& s, double& out);

// A character as an error message shows it: 'x', '\t' or 0x1f.
std::string printable(char c);

// Whether the line is blank or a '#' comment.
bool is_blank_or_comment(const std::string& line);

}  // namespace gp
