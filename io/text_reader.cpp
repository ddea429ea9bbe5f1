// TextReader: see text_reader.h.
#include "io/text_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/error.h"

namespace evomesh {

namespace {

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "not a regular file";
}

[[noreturn]] void not_regular(const std::string& path, mode_t mode) {
  throw InputError(path, 0, std::string("is not a regular file (") + file_kind(mode) + "); evomesh reads mesh files only");
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

FileText read_file_text(const std::string& path) {
  // The kind is checked before opening (open() of a FIFO blocks, /dev/zero never ends), and again
  // on the descriptor, opened without blocking, in case the path changed in between.
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) not_regular(path, st.st_mode);
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (f.fd < 0) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  if (::fstat(f.fd, &st) != 0) throw InputError(path, 0, std::string("cannot read: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) not_regular(path, st.st_mode);
  // One buffer of the file's size, not zero-filled; + 1 byte shows a file that grew since fstat.
  FileText out;
  std::size_t capacity = static_cast<std::size_t>(st.st_size > 0 ? st.st_size : 0) + 1;
  out.data_.reset(new char[capacity]);
  std::size_t have = 0;
  for (;;) {
    if (have == capacity) {
      std::unique_ptr<char[]> bigger(new char[capacity * 2]);
      std::memcpy(bigger.get(), out.data_.get(), have);
      out.data_ = std::move(bigger);
      capacity *= 2;
    }
    const ssize_t n = ::read(f.fd, out.data_.get() + have, capacity - have);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, 0, std::string("cannot read: ") + std::strerror(errno));
    }
    have += static_cast<std::size_t>(n);
  }
  out.size_ = have;
  return out;
}

std::string read_text_file(const std::string& path) {
  const FileText t = read_file_text(path);
  return std::string(t.view());
}

std::string number_text(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string quote_token(std::string_view s) {
  std::string out = "'";
  const std::size_t limit = 40;
  for (std::size_t i = 0; i < s.size() && i < limit; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (s.size() > limit) out += "...";
  return out + "'";
}

TextReader::TextReader(std::string source, std::string_view text, std::int64_t first_line)
    : source_(std::move(source)), text_(text), line_(first_line), token_line_(first_line) {
  if (text_.size() >= 3 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
}

void TextReader::skip_space() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (comment_ != '\0' && c == comment_) {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
}

bool TextReader::at_end() {
  skip_space();
  return pos_ >= text_.size();
}

static bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

std::string_view TextReader::token(const char* what) {
  skip_space();
  // At the end, errors keep the line of the last token (the last line with content).
  if (pos_ >= text_.size()) fail(std::string("unexpected end of file (expected ") + what + ")");
  const std::size_t begin = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_]) && !(comment_ != '\0' && text_[pos_] == comment_)) ++pos_;
  token_line_ = line_;
  return text_.substr(begin, pos_ - begin);
}

std::string_view TextReader::peek() {
  skip_space();
  std::size_t end = pos_;
  while (end < text_.size() && !is_space(text_[end]) && !(comment_ != '\0' && text_[end] == comment_)) ++end;
  return text_.substr(pos_, end - pos_);
}

static bool equal_ignore_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

void TextReader::expect(std::string_view word, bool ignore_case) {
  skip_space();
  if (pos_ >= text_.size()) fail("missing " + std::string(word) + " (the file ends after this line)");
  const std::string_view t = token(std::string(word).c_str());
  if (ignore_case ? !equal_ignore_case(t, word) : t != word)
    fail("expected " + std::string(word) + ", found " + quote_token(t));
}

std::string TextReader::quoted(const char* what) {
  skip_space();
  if (pos_ < text_.size() && text_[pos_] == '"') {
    const std::size_t begin = pos_ + 1;
    std::size_t end = begin;
    while (end < text_.size() && text_[end] != '"' && text_[end] != '\n') ++end;
    token_line_ = line_;
    if (end >= text_.size() || text_[end] != '"') fail(std::string("unterminated quoted ") + what);
    pos_ = end + 1;
    return std::string(text_.substr(begin, end - begin));
  }
  return std::string(token(what));
}

bool TextReader::skip_past(std::string_view word) {
  while (!at_end()) {
    if (token("section end") == word) return true;
  }
  return false;
}

bool TextReader::parse_real(std::string_view s, double& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '+' || *b == '-')) return false;
  }
  if (b == e) return false;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e;
}

bool TextReader::parse_integer(std::string_view s, std::int64_t& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '+' || *b == '-')) return false;
  }
  if (b == e) return false;
  const auto r = std::from_chars(b, e, v, 10);
  return r.ec == std::errc() && r.ptr == e;
}

double TextReader::real(const char* what) {
  const std::string_view t = token(what);
  double v = 0;
  if (!parse_real(t, v)) {
    // Tell a number with trailing junk ("1.0abc") or out of range ("1e999") from a non-number.
    const char* b = t.data() + ((!t.empty() && t[0] == '+') ? 1 : 0);
    const auto r = std::from_chars(b, t.data() + t.size(), v, std::chars_format::general);
    if (r.ec == std::errc::result_out_of_range)
      fail(std::string(what) + ": number " + quote_token(t) + " is out of the range of a double");
    if (r.ec == std::errc() && r.ptr != b)
      fail(std::string(what) + ": trailing characters in number " + quote_token(t));
    fail(std::string("expected a number (") + what + "), found " + quote_token(t));
  }
  if (!std::isfinite(v)) fail(std::string(what) + ": " + quote_token(t) + " is not a finite number");
  return v;
}

std::int64_t TextReader::integer(const char* what) {
  const std::string_view t = token(what);
  std::int64_t v = 0;
  if (!parse_integer(t, v)) {
    const char* b = t.data() + ((!t.empty() && t[0] == '+') ? 1 : 0);
    const auto r = std::from_chars(b, t.data() + t.size(), v, 10);
    if (r.ec == std::errc::result_out_of_range)
      fail(std::string(what) + ": integer " + quote_token(t) + " is out of range");
    if (r.ec == std::errc() && r.ptr != b)
      fail(std::string(what) + ": trailing characters in integer " + quote_token(t));
    fail(std::string("expected an integer (") + what + "), found " + quote_token(t));
  }
  return v;
}

std::int64_t TextReader::integer_in(const char* what, std::int64_t lo, std::int64_t hi) {
  const std::int64_t v = integer(what);
  if (v < lo || v > hi)
    fail(std::string(what) + " " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]");
  return v;
}

std::int64_t TextReader::count(const char* what, std::int64_t min_tokens_per_item) {
  const std::int64_t n = integer(what);
  check_count(what, n, min_tokens_per_item);
  return n;
}

void TextReader::check_count(const char* what, std::int64_t n, std::int64_t min_tokens_per_item) const {
  if (n < 0) fail(std::string(what) + " " + std::to_string(n) + " is negative");
  if (min_tokens_per_item < 1) min_tokens_per_item = 1;
  const std::int64_t room = static_cast<std::int64_t>((remaining_bytes() + 1) / 2) / min_tokens_per_item;
  if (n > room)
    fail(std::string(what) + " " + std::to_string(n) + " is absurd: only " + std::to_string(remaining_bytes()) +
         " bytes remain in the file");
}

void TextReader::fail(const std::string& problem) const { throw InputError(source_, token_line_, problem); }

void TextReader::fail_at(std::int64_t line, const std::string& problem) const {
  throw InputError(source_, line, problem);
}

}  // namespace evomesh
