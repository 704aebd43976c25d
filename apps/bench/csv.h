#pragma once
// RFC 4180 CSV cells for the bench's files: a field holding a comma, a quote or a line break is
// quoted (quotes doubled), so that spreadsheets and csv readers see the columns the header names.

#include <string>
#include <vector>

namespace lmm {

std::string csv_field(const std::string& text);

// The fields of one line (no line breaks inside fields). Throws Error on an unterminated quote
// or text after a closing quote; `where` ("file:line") prefixes the message.
std::vector<std::string> split_csv_line(const std::string& line, const std::string& where);

}  // namespace lmm
