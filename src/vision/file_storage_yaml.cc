#include "vision/file_storage_yaml.h"

#include <charconv>
#include <climits>
#include <cstdio>
#include <functional>
#include <set>
#include <vector>

#include "core/errors.h"

namespace handar {
namespace {

constexpr size_t kMaxLineBytes = 4096;  // OpenCV's longest string is 4096 bytes
constexpr int kMaxBlockDepth = 32;
constexpr int kMaxFlowDepth = 8;

bool IsLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsKeyChar(char c) { return IsLetter(c) || IsDigit(c) || c == '_' || c == '-' || c == ' '; }

// What OpenCV's reader takes for the start of a number (and then reads with strtol/strtod).
bool StartsNumber(char c, char next) {
  return IsDigit(c) || ((c == '-' || c == '+') && (IsDigit(next) || next == '.')) ||
         (c == '.' && (IsLetter(next) || IsDigit(next)));
}

// Empty when `token` is a number that OpenCV reads as written, else what is wrong with it.
std::string NumberProblem(std::string_view token) {
  const bool sign = token[0] == '+' || token[0] == '-';
  const std::string_view magnitude = token.substr(sign ? 1 : 0);
  for (const char* inf : {".inf", ".Inf", ".INF"})
    if (magnitude == inf) return "";
  for (const char* nan : {".nan", ".NaN", ".Nan", ".NAN"})
    if (magnitude == nan) return sign ? "a signed .nan" : "";
  size_t i = 0, digits = 0;
  while (i < magnitude.size() && IsDigit(magnitude[i])) ++i, ++digits;
  const bool point = i < magnitude.size() && magnitude[i] == '.';
  if (point)
    for (++i; i < magnitude.size() && IsDigit(magnitude[i]);) ++i, ++digits;
  bool exponent = false, negative_exponent = false;
  // Without a '.', OpenCV takes an upper-case exponent for the end of an int.
  if (digits > 0 && !point && i < magnitude.size() && magnitude[i] == 'E')
    return "an 'E' exponent without a '.' (OpenCV reads it as an int; write 'e')";
  if (digits > 0 && i < magnitude.size() && (magnitude[i] == 'e' || magnitude[i] == 'E')) {
    exponent = true;
    ++i;
    if (i < magnitude.size() && (magnitude[i] == '+' || magnitude[i] == '-'))
      negative_exponent = magnitude[i++] == '-';
    size_t exponent_digits = 0;
    while (i < magnitude.size() && IsDigit(magnitude[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) digits = 0;
  }
  if (digits == 0 || i != magnitude.size()) return "not a number";
  const std::string_view unsigned_token = token.substr(token[0] == '+' ? 1 : 0);
  const char* first = unsigned_token.data();
  const char* last = first + unsigned_token.size();
  if (!point && !exponent) {
    if (magnitude.size() > 1 && magnitude[0] == '0')
      return "an integer with a leading zero (OpenCV would read it as octal)";
    long long value = 0;
    const auto [end, error] = std::from_chars(first, last, value);
    if (error != std::errc() || end != last || value < INT_MIN || value > INT_MAX)
      return "an integer outside the int range";
    return "";
  }
  double value = 0;
  const auto [end, error] = std::from_chars(first, last, value);
  // Underflow reads as 0 or a subnormal; overflow would be an infinity nobody wrote.
  if (error == std::errc::result_out_of_range && !negative_exponent)
    return "a number outside the double range";
  return "";
}

struct Line {
  size_t number;          // 1-based
  size_t indent;          // leading spaces
  std::string_view body;  // after the indent, without trailing spaces or '\r'
  bool skip;              // blank or a comment line
};

struct Cursor {
  size_t line;    // index into the lines
  size_t column;  // into the line's body
};

class Checker {
 public:
  Checker(std::string_view text, const std::string& origin);
  void Run();

 private:
  [[noreturn]] void Refuse(size_t line, const std::string& what) const {
    throw InputError(origin_ + ": line " + std::to_string(lines_[line].number) + ": " + what);
  }
  size_t NextContent();
  void BlockMap(size_t indent, int depth);
  void BlockSeq(size_t indent, int depth);
  void Value(size_t line, size_t column, size_t parent_indent, int depth, const std::string& owner);
  void Below(size_t header, size_t parent_indent, int depth, bool map_only,
             const std::string& owner);
  void LineEnd(size_t line, size_t column) const;
  void Scalar(size_t line, size_t* column, bool in_flow) const;
  void PlainScalar(size_t line, size_t* column, bool in_flow) const;
  void Flow(Cursor* at, size_t min_indent, int depth);
  char FlowPeek(Cursor* at, size_t min_indent, size_t open_line) const;
  std::string FlowKey(Cursor* at) const;

  const std::string& origin_;
  std::vector<Line> lines_;
  size_t at_ = 0;  // the first line not yet taken
};

Checker::Checker(std::string_view text, const std::string& origin) : origin_(origin) {
  for (size_t start = 0, number = 1; start < text.size(); ++number) {
    const size_t end = std::min(text.find('\n', start), text.size());
    std::string_view raw = text.substr(start, end - start);
    start = end + 1;
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    const size_t indent = std::min(raw.find_first_not_of(' '), raw.size());
    std::string_view body = raw.substr(indent);
    body = body.substr(0, body.find_last_not_of(' ') + 1);
    const bool comment = !body.empty() && body[0] == '#';
    lines_.push_back({number, indent, body, body.empty() || comment});
    if (raw.size() > kMaxLineBytes) Refuse(lines_.size() - 1, "longer than 4096 bytes");
    for (const char c : body) {
      const auto byte = static_cast<unsigned char>(c);
      if (byte >= 0x20 && byte != 0x7f) continue;
      if (c == '\t' && comment) continue;
      char what[64];
      std::snprintf(what, sizeof what, "a control character (byte 0x%02x)", byte);
      Refuse(lines_.size() - 1, c == '\0'   ? "holds a NUL byte"
                                : c == '\t' ? "a tab (YAML indents and separates with spaces)"
                                            : what);
    }
  }
}

void Checker::Run() {
  const std::string expected = " (handar reads OpenCV's YAML FileStorage: '%YAML:1.0' on line 1)";
  if (lines_.empty()) throw InputError(origin_ + ": line 1: an empty file" + expected);
  const Line& first = lines_[0];
  const std::string_view directive = first.body;
  if (first.indent != 0 || directive.empty() || directive[0] != '%') {
    const std::string_view start = first.body;
    if (start.substr(0, 3) == "\xef\xbb\xbf") Refuse(0, "a byte-order mark" + expected);
    if (!start.empty() && start[0] == '<') Refuse(0, "an XML FileStorage file" + expected);
    if (!start.empty() && start[0] == '{') Refuse(0, "a JSON FileStorage file" + expected);
    Refuse(0, "no '%YAML' directive" + expected);
  }
  const bool version_prefix =
      directive.substr(0, 8) == "%YAML:1." || directive.substr(0, 8) == "%YAML 1.";
  if (!version_prefix || directive.size() != 9 || directive[8] < '0' || directive[8] > '2') {
    if (version_prefix && directive.size() > 9 && IsDigit(directive[8]))
      Refuse(0, "more after the '%YAML' directive" + expected);
    Refuse(0, "an unsupported '%YAML' directive" + expected);
  }
  at_ = 1;
  const size_t start = NextContent();
  if (start < lines_.size() && lines_[start].body.substr(0, 3) == "---") {
    if (lines_[start].indent != 0 || lines_[start].body != "---")
      Refuse(start, "more after the document start '---'");
    at_ = start + 1;
  }
  if (NextContent() == lines_.size())
    throw InputError(origin_ + ": holds no named values (an empty YAML document)");
  BlockMap(0, 0);
}

size_t Checker::NextContent() {
  while (at_ < lines_.size() && lines_[at_].skip) ++at_;
  return at_;
}

void Checker::BlockMap(size_t indent, int depth) {
  std::set<std::string, std::less<>> keys;
  for (size_t line; (line = NextContent()) < lines_.size();) {
    if (lines_[line].indent < indent) return;
    const std::string_view body = lines_[line].body;
    if (lines_[line].indent > indent)
      Refuse(line, "unexpected indentation (the keys of this map start at column " +
                       std::to_string(indent + 1) + ")");
    if (!IsLetter(body[0]) && body[0] != '_') {
      if (body.substr(0, 3) == "---") Refuse(line, "a second document start '---'");
      if (body.substr(0, 3) == "...") Refuse(line, "a document end '...'");
      if (body.substr(0, 5) == "%YAML") Refuse(line, "a '%YAML' directive after the first line");
      if (body[0] == '%') Refuse(line, "a directive after the first line");
      if (body[0] == '-') Refuse(line, "a sequence item '-' among the keys of a map");
      Refuse(line, "expected 'key: value' (a key starts with a letter or '_')");
    }
    size_t column = 0;
    while (column < body.size() && IsKeyChar(body[column])) ++column;
    if (column == body.size() || body[column] != ':')
      Refuse(line, "expected ':' after the key '" +
                       std::string(body.substr(0, body.find_last_not_of(' ', column - 1) + 1)) +
                       "' (a key holds letters, digits, '_', '-' and spaces)");
    const std::string key(body.substr(0, body.find_last_not_of(' ', column - 1) + 1));
    if (!keys.insert(key).second) Refuse(line, "the key '" + key + "' twice in one map");
    at_ = line + 1;
    Value(line, column + 1, indent, depth, "'" + key + "'");
  }
}

void Checker::BlockSeq(size_t indent, int depth) {
  for (size_t line; (line = NextContent()) < lines_.size();) {
    if (lines_[line].indent < indent) return;
    const std::string_view body = lines_[line].body;
    if (lines_[line].indent > indent)
      Refuse(line, "unexpected indentation (the items of this sequence start at column " +
                       std::to_string(indent + 1) + ")");
    if (body[0] != '-' || (body.size() > 1 && body[1] != ' '))
      Refuse(line, "expected a sequence item '- ...' (a key among the items of a sequence)");
    at_ = line + 1;
    Value(line, 1, indent, depth, "the '-' item");
  }
}

// The value of a key or a sequence item whose line is `line`, from `column` on.
void Checker::Value(size_t line, size_t column, size_t parent_indent, int depth,
                    const std::string& owner) {
  const std::string_view body = lines_[line].body;
  while (column < body.size() && body[column] == ' ') ++column;
  if (column == body.size() || body[column] == '#') {
    Below(line, parent_indent, depth, false, owner);
    return;
  }
  if (body.substr(column, 2) == "!!") {
    const size_t end = std::min(body.find(' ', column), body.size());
    const std::string_view tag = body.substr(column, end - column);
    if (tag != "!!opencv-matrix" && tag != "!!opencv-nd-matrix" && tag != "!!opencv-sparse-matrix")
      Refuse(line, "the type tag '" + std::string(tag) +
                       "' (only !!opencv-matrix, !!opencv-nd-matrix, !!opencv-sparse-matrix)");
    LineEnd(line, end);
    Below(line, parent_indent, depth, true, owner);
    return;
  }
  if (body[column] == '!') Refuse(line, "a type tag other than !!opencv-matrix");
  if (body[column] == '[' || body[column] == '{') {
    Cursor at{line, column};
    Flow(&at, parent_indent + 2, 1);
    LineEnd(at.line, at.column);
    at_ = at.line + 1;
    return;
  }
  if (body[column] == '-' && (column + 1 == body.size() || body[column + 1] == ' '))
    Refuse(line, "a sequence on the line of " + owner + " (start it on the next line)");
  Scalar(line, &column, false);
  LineEnd(line, column);
}

// The block collection or flow value on the lines below `header`, indented more than it.
void Checker::Below(size_t header, size_t parent_indent, int depth, bool map_only,
                    const std::string& owner) {
  const size_t line = NextContent();
  if (line == lines_.size() || lines_[line].indent <= parent_indent)
    Refuse(header, owner + (map_only ? " has no fields below it" : " has no value"));
  if (depth + 1 > kMaxBlockDepth) Refuse(line, "nested deeper than 32 levels");
  const std::string_view body = lines_[line].body;
  const bool sequence = body[0] == '-' && (body.size() == 1 || body[1] == ' ');
  const bool flow = body[0] == '[' || body[0] == '{';
  if (map_only && (sequence || flow)) Refuse(line, "a matrix's fields must be 'key: value' lines");
  if (sequence) {
    BlockSeq(lines_[line].indent, depth + 1);
  } else if (flow) {
    Cursor at{line, 0};
    Flow(&at, parent_indent + 2, 1);
    LineEnd(at.line, at.column);
    at_ = at.line + 1;
  } else {
    BlockMap(lines_[line].indent, depth + 1);
  }
}

// Nothing but spaces or a comment after a value.
void Checker::LineEnd(size_t line, size_t column) const {
  const std::string_view body = lines_[line].body;
  while (column < body.size() && body[column] == ' ') ++column;
  if (column < body.size() && body[column] != '#')
    Refuse(line, "unexpected '" + std::string(1, body[column]) + "' after the value");
}

// A number, a double-quoted string or a plain string at `*column`; `*column` is left after it.
void Checker::Scalar(size_t line, size_t* column, bool in_flow) const {
  const std::string_view body = lines_[line].body;
  const char c = body[*column];
  const char next = *column + 1 < body.size() ? body[*column + 1] : '\0';
  if (c == '"') {
    for (size_t i = *column + 1; i < body.size(); ++i) {
      if (body[i] == '"') {
        *column = i + 1;
        return;
      }
      if (body[i] != '\\') continue;
      const char escape = i + 1 < body.size() ? body[i + 1] : '\0';
      // No \xHH: OpenCV 4.6 misreads it (it skips the character after the digits).
      if (escape != '"' && escape != '\\' && escape != '\'' && escape != 'n' && escape != 'r' &&
          escape != 't')
        Refuse(line, "an escape other than \\\" \\\\ \\' \\n \\r \\t in a quoted string");
      ++i;
    }
    Refuse(line, "a quoted string that does not end on its line");
  }
  if (c == '\'') Refuse(line, "a single-quoted string (use double quotes)");
  if (StartsNumber(c, next)) {
    size_t end = *column;
    while (end < body.size() && body[end] != ' ' && body[end] != '#' &&
           !(in_flow && (body[end] == ',' || body[end] == ']' || body[end] == '}')))
      ++end;
    const std::string_view token = body.substr(*column, end - *column);
    const std::string problem = NumberProblem(token);
    if (!problem.empty())
      Refuse(line, "'" + std::string(token) + "' is " + problem +
                       (problem == "not a number" ? " (quote a string that starts with a digit, "
                                                    "'+', '-' or '.')"
                                                  : ""));
    *column = end;
    return;
  }
  PlainScalar(line, column, in_flow);
}

// An unquoted string: it starts with a letter, '_', '/', '~', '(', ')', ';', "./", "../" or a
// byte of a UTF-8 sequence and holds none of the characters YAML or OpenCV give a meaning.
void Checker::PlainScalar(size_t line, size_t* column, bool in_flow) const {
  const std::string_view body = lines_[line].body;
  const char c = body[*column];
  const char next = *column + 1 < body.size() ? body[*column + 1] : '\0';
  const bool high = static_cast<unsigned char>(c) >= 0x80;
  const bool word_start = IsLetter(c) || c == '_' || c == '/' || c == '~' || c == '(' || c == ')' ||
                          c == ';' || high;  // '(' ')' ';': OpenCV writes them bare
  if (!word_start && !(c == '.' && (next == '.' || next == '/')))
    Refuse(line, "unexpected '" + std::string(1, c) + "' (quote a string that starts with it)");
  size_t end = *column;
  for (; end < body.size(); ++end) {
    const char d = body[end];
    if (in_flow && (d == ',' || d == ']' || d == '}')) break;
    if (d == ':')
      Refuse(line,
             "':' in an unquoted string (quote it; a map under a key or '-' starts on "
             "the next line)");
    if (d == '#')
      Refuse(line,
             "'#' in an unquoted string (OpenCV would read a comment as part "
             "of it; quote the string)");
    if (d == '"' || d == '\'' || d == '[' || d == ']' || d == '{' || d == '}' || d == '!' ||
        d == '&' || d == '*' || d == '|' || d == '>' || d == '%' || d == '@' || d == '`')
      Refuse(line, "'" + std::string(1, d) + "' in an unquoted string (quote it)");
  }
  *column = end;
}

// Skips spaces, comments and line ends inside a flow collection; the character there.
char Checker::FlowPeek(Cursor* at, size_t min_indent, size_t open_line) const {
  for (;;) {
    const std::string_view body = lines_[at->line].body;
    while (at->column < body.size() && body[at->column] == ' ') ++at->column;
    if (at->column < body.size() && body[at->column] != '#') return body[at->column];
    size_t next = at->line + 1;
    while (next < lines_.size() && lines_[next].skip) ++next;
    if (next == lines_.size()) Refuse(open_line, "a '[' or '{' that is never closed");
    if (lines_[next].indent < min_indent)
      Refuse(next, "a continued '[...]' or '{...}' must be indented at least " +
                       std::to_string(min_indent) + " spaces");
    *at = {next, 0};
  }
}

// `key:` in a flow map.
std::string Checker::FlowKey(Cursor* at) const {
  const std::string_view body = lines_[at->line].body;
  size_t end = at->column;
  if (end < body.size() && (IsLetter(body[end]) || body[end] == '_'))
    while (end < body.size() && IsKeyChar(body[end])) ++end;
  if (end == at->column || end == body.size() || body[end] != ':')
    Refuse(at->line, "expected 'key:' in '{...}'");
  std::string key(body.substr(at->column, end - at->column));
  key.erase(key.find_last_not_of(' ') + 1);
  at->column = end + 1;
  return key;
}

// "[ item, ... ]" or "{ key: item, ... }" from `*at`, across lines indented at least
// `min_indent`; `*at` is left after the closing bracket.
void Checker::Flow(Cursor* at, size_t min_indent, int depth) {
  if (depth > kMaxFlowDepth) Refuse(at->line, "'[...]' or '{...}' nested deeper than 8 levels");
  const size_t open_line = at->line;
  const bool map = lines_[at->line].body[at->column] == '{';
  const char close = map ? '}' : ']';
  ++at->column;
  std::set<std::string, std::less<>> keys;
  for (bool first = true;; first = false) {
    char c = FlowPeek(at, min_indent, open_line);
    if (c == close) {
      ++at->column;
      return;
    }
    if (c == ']' || c == '}')
      Refuse(at->line, "'" + std::string(1, c) + "' where '" + std::string(1, close) + "' closes");
    if (!first) {
      if (c != ',')
        Refuse(at->line,
               "expected ',' or '" + std::string(1, close) + "', not '" + std::string(1, c) + "'");
      ++at->column;
      c = FlowPeek(at, min_indent, open_line);
      if (c == ']' || c == '}') Refuse(at->line, "a ',' before '" + std::string(1, c) + "'");
    }
    if (map) {
      const std::string key = FlowKey(at);
      if (!keys.insert(key).second) Refuse(at->line, "the key '" + key + "' twice in one map");
      c = FlowPeek(at, min_indent, open_line);
    }
    if (c == '[' || c == '{') {
      Flow(at, min_indent, depth + 1);
    } else if (c == ',' || c == ':') {
      Refuse(at->line, "a missing value before '" + std::string(1, c) + "'");
    } else {
      Scalar(at->line, &at->column, true);
    }
  }
}

}  // namespace

void CheckFileStorageYaml(std::string_view text, const std::string& origin) {
  Checker(text, origin).Run();
}

}  // namespace handar
