// core/io/text_tokens.h — whitespace tokens of a text file with their 1-based line numbers, and strict number
// parsing, shared by the readers of the line-oriented motion formats (BVH, ASF/AMC, TRC). LF, CRLF and lone
// CR all end a line, so files with mixed line endings (CMU's BVH) count lines as a text editor does.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mocap {

struct TextToken {
  std::string_view text;
  int line = 0;  // 1-based.
};

// One line of a text: its text without the line ending and its 1-based number.
struct TextLine {
  std::string_view text;
  int number = 0;
};

// Lines of text (the views point into text, which must outlive them). A final line without an ending counts.
std::vector<TextLine> SplitLines(std::string_view text);
// Whitespace-separated (space, tab, CR, LF, FF, VT) tokens of text, with their lines.
std::vector<TextToken> Tokenize(std::string_view text);
// Whitespace-separated tokens of one line.
std::vector<std::string_view> SplitWhitespace(std::string_view line);
// Fields of one line split at every `separator` (empty fields kept).
std::vector<std::string_view> SplitAt(std::string_view line, char separator);
std::string_view TrimWhitespace(std::string_view s);

// The whole token as a finite double ("+1", ".5", "-2e-3" accepted; "nan", "inf", "1x", "" rejected).
bool ParseFiniteDouble(std::string_view token, double* value);
// The whole token as a decimal integer in [min, max].
bool ParseInteger(std::string_view token, long long min, long long max, long long* value);

}  // namespace mocap
