// TextReader: the whitespace tokenizer shared by the mesh file readers (Gmsh .msh, VTK .vtu data
// arrays, Medit .mesh).
//
//  - Works on text already in memory (a std::string_view the caller keeps alive); `read_file_text`
//    loads a whole file (regular files only).
//  - Tokens are separated by spaces, tabs, '\r', '\n', '\f', '\v', so CRLF files read like LF files.
//    A UTF-8 byte-order mark at the very start is skipped. An optional comment character (Medit's '#')
//    makes the rest of a line whitespace.
//  - Every token knows its line; every error is an InputError "FILE:LINE: problem" at the line of the
//    token at fault (or of the end of the text for a truncated file).
//  - Numbers are parsed with std::from_chars (locale independent): the whole token must be the number
//    ("1.0abc" is refused), a leading '+' is accepted, doubles must be finite, integers are 64-bit.
//  - `count` checks a count against the bytes that remain before anyone reserves memory for it, so a
//    corrupt header cannot make a reader allocate gigabytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace evomesh {

/// The bytes of a whole file, in one buffer of the file's size.
class FileText {
public:
  std::string_view view() const { return std::string_view(data_.get(), size_); }
  std::size_t size() const { return size_; }

private:
  friend FileText read_file_text(const std::string& path);
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0;
};

/// Reads the whole file `path`. InputError(path, 0, ...) when it cannot be opened or read, and
/// "is not a regular file (a FIFO)" for a directory, FIFO, socket or device, refused before it is
/// opened for reading (a FIFO would block, /dev/zero would never end).
FileText read_file_text(const std::string& path);
/// The same into a string (a copy of the text: read_file_text is the one the readers use).
std::string read_text_file(const std::string& path);

class TextReader {
public:
  /// `text` must outlive the reader. `first_line` is the line number of text[0] (for sub-ranges).
  TextReader(std::string source, std::string_view text, std::int64_t first_line = 1);

  const std::string& source() const { return source_; }
  /// Line of the last token returned (or of the current position before the first token).
  std::int64_t line() const { return token_line_; }
  /// Line of the current position (after the last token), e.g. the last line of a truncated file.
  std::int64_t position_line() const { return line_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining_bytes() const { return text_.size() - pos_; }

  /// Makes `c` start a comment that runs to the end of the line ('\0' = no comments, the default).
  void set_comment_char(char c) { comment_ = c; }

  /// Skips whitespace and comments; true when no token remains.
  bool at_end();
  /// The next token; at the end of the text, an InputError "unexpected end of file (expected WHAT)".
  std::string_view token(const char* what);
  /// The next token without consuming it (empty at the end of the text).
  std::string_view peek();
  /// Consumes the next token, which must be `word` (case-sensitive unless `ignore_case`).
  void expect(std::string_view word, bool ignore_case = false);
  /// A double-quoted string on the current line (Gmsh names); a token without quotes is accepted too.
  std::string quoted(const char* what);
  /// Skips tokens up to and including the token `word`; false (at the end) when it never comes.
  bool skip_past(std::string_view word);

  double real(const char* what);
  std::int64_t integer(const char* what);
  /// An integer in [lo, hi].
  std::int64_t integer_in(const char* what, std::int64_t lo, std::int64_t hi);
  /// A count of items, each made of at least `min_tokens_per_item` tokens: refused when negative or
  /// when it could not fit in the bytes that remain (every token takes at least two bytes).
  std::int64_t count(const char* what, std::int64_t min_tokens_per_item = 1);
  /// The same check on a count read otherwise (InputError at the last token's line).
  void check_count(const char* what, std::int64_t n, std::int64_t min_tokens_per_item = 1) const;

  [[noreturn]] void fail(const std::string& problem) const;
  [[noreturn]] void fail_at(std::int64_t line, const std::string& problem) const;

  /// Parsers used by the readers on tokens they obtained otherwise; true on success.
  static bool parse_real(std::string_view s, double& v);
  static bool parse_integer(std::string_view s, std::int64_t& v);

private:
  void skip_space();

  std::string source_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
  std::int64_t token_line_ = 1;
  char comment_ = '\0';
};

/// Shortest round-trip text of a double, for messages ("1e+41").
std::string number_text(double v);
/// A token quoted for a message, shortened when long: 'abc'.
std::string quote_token(std::string_view s);

}  // namespace evomesh
