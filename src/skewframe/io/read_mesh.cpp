// read_mesh: checks the input file and dispatches on its extension (case-insensitive)
// to the gmsh-based or hand-written readers. Also implements the token cursor the
// hand-written parsers share (detail::TextCursor).
#include "skewframe/io/read_mesh.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Formats gmsh meshes itself: its own .geo scripts and CAD files (OpenCASCADE).
bool is_meshed_by_gmsh(const std::string& ext) {
  for (const char* e : {".geo", ".step", ".stp", ".brep", ".iges", ".igs"})
    if (ext == e) return true;
  return false;
}

}  // namespace

void check_input_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError(path + ": no such file");
  if (fs::is_directory(st)) throw InputError(path + ": is a directory, not a mesh file");
  // FIFOs, devices...: reading them could block or never end.
  if (!fs::is_regular_file(st)) throw InputError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  if (fs::file_size(path, ec) == 0 && !ec) throw InputError(path + ": file is empty");
}

std::string read_file_contents(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": read error: " + std::strerror(errno));
  if (data.empty()) throw InputError(path + ": file is empty");
  return data;
}

void parse_mesh_size(const std::string& text, ReadOptions& ro, const std::string& option) {
  if (text.empty()) return;
  const bool relative = text.back() == '%';
  const std::string num = relative ? text.substr(0, text.size() - 1) : text;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(num, &used);
  } catch (...) {
    used = 0;
  }
  if (used != num.size() || num.empty() || !std::isfinite(v) || !(v > 0)) {
    throw UsageError(option + " must be a positive length or a percentage such as 2.5%, not '" + text + "'");
  }
  if (relative) ro.size_relative = v / 100; else ro.size = v;
}

RawMesh read_mesh(const std::string& path, const ReadOptions& opt) {
  check_input_file(path);
  const std::string ext = lower(fs::path(path).extension().string());
  RawMesh mesh;
  if (ext == ".msh") {
    mesh = read_msh(path);
  } else if (is_meshed_by_gmsh(ext)) {
    mesh = mesh_geo_file(path, opt);
  } else if (ext == ".mesh") {
    mesh = parse_medit(read_file_contents(path), path);
  } else if (ext == ".obj") {
    mesh = parse_obj(read_file_contents(path), path);
  } else if (ext == ".off") {
    mesh = parse_off(read_file_contents(path), path);
  } else if (ext == ".vtk") {
    mesh = parse_vtk(read_file_contents(path), path);
  } else if (ext == ".stl") {
    mesh = parse_stl(read_file_contents(path), path);
  } else {
    throw InputError(path + ": unknown mesh format '" + ext +
                     "' (expected a mesh: .msh, .mesh, .obj, .off, .vtk, .stl; or a model gmsh meshes: .geo, "
                     "CAD .step, .stp, .brep, .iges, .igs)");
  }
  mesh.source = path;
  return mesh;
}

namespace detail {

namespace {
// Everything up to the space, except the newline, separates tokens (NUL included).
bool is_blank(char c) { return c != '\n' && static_cast<unsigned char>(c) <= ' '; }
}  // namespace

std::string printable(std::string_view token) {
  std::string out;
  for (char c : token.substr(0, 24)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u >= 0x7f) ? '?' : c;
  }
  if (token.size() > 24) out += "...";
  return out;
}

TextCursor::TextCursor(std::string_view data, const std::string& name, bool hash_comments)
    : data_(data), name_(name), hash_comments_(hash_comments) {}

void TextCursor::skip_blanks(bool cross_lines) {
  while (pos_ < data_.size()) {
    const char c = data_[pos_];
    if (c == '\n') {
      if (!cross_lines) return;
      ++line_;
      ++pos_;
    } else if (hash_comments_ && c == '#') {
      while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
    } else if (is_blank(c)) {
      ++pos_;
    } else {
      return;
    }
  }
}

bool TextCursor::at_end() {
  skip_blanks(true);
  token_line_ = line_;
  return pos_ == data_.size();
}

std::string_view TextCursor::next(const char* what) {
  skip_blanks(true);
  token_line_ = line_;
  if (pos_ == data_.size())
    fail(std::string("unexpected end of file while reading ") + what + " (truncated file?)");
  std::string_view tok;
  next_in_line(tok);
  return tok;
}

std::string_view TextCursor::peek() {
  // Leaves the position untouched: binary data may follow the current line.
  const std::size_t saved_pos = pos_;
  const int saved_line = line_;
  skip_blanks(true);
  std::string_view tok;
  next_in_line(tok);
  pos_ = saved_pos;
  line_ = saved_line;
  return tok;
}

bool TextCursor::next_in_line(std::string_view& token) {
  skip_blanks(false);
  token_line_ = line_;
  if (pos_ == data_.size() || data_[pos_] == '\n') return false;
  const std::size_t start = pos_;
  while (pos_ < data_.size() && data_[pos_] != '\n' && !is_blank(data_[pos_]) &&
         !(hash_comments_ && data_[pos_] == '#'))
    ++pos_;
  token = data_.substr(start, pos_ - start);
  return true;
}

void TextCursor::skip_line() {
  while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  if (pos_ < data_.size()) {
    ++pos_;
    ++line_;
  }
}

long long TextCursor::to_int(std::string_view tok, const char* what) const {
  std::string_view digits = tok;
  if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc::result_out_of_range) fail(std::string(what) + " out of range: '" + printable(tok) + "'");
  if (ec != std::errc() || ptr != digits.data() + digits.size())
    fail(std::string("expected an integer (") + what + "), got '" + printable(tok) + "'");
  return v;
}

double TextCursor::to_real(std::string_view tok, const char* what) const {
  std::string_view digits = tok;
  if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc::result_out_of_range)
    fail(std::string(what) + " out of range: '" + printable(tok) + "'");
  if (ec != std::errc() || ptr != digits.data() + digits.size())
    fail(std::string("expected a number (") + what + "), got '" + printable(tok) + "'");
  if (!std::isfinite(v)) fail(std::string("non-finite ") + what + " '" + printable(tok) + "' (NaN or Inf)");
  return v;
}

void TextCursor::check_count(long long count, std::size_t min_bytes, const char* what) {
  if (count < 0) fail("negative " + std::string(what) + " count " + std::to_string(count));
  if (count > INT_MAX ||
      static_cast<unsigned long long>(count) > (remaining() + 1) / std::max<std::size_t>(min_bytes, 1))
    fail(std::to_string(count) + " " + what + " declared, more than the rest of the file can hold"
         " (truncated file?)");
}

std::string_view TextCursor::take(std::size_t n, const char* what) {
  if (n > remaining())
    fail(std::string("unexpected end of file in binary ") + what + " (truncated file?)");
  std::string_view block = data_.substr(pos_, n);
  pos_ += n;
  return block;
}

void TextCursor::fail(const std::string& problem) const { fail_at(token_line_, problem); }

void TextCursor::fail_at(int line, const std::string& problem) const {
  throw InputError(name_ + ": line " + std::to_string(line) + ": " + problem);
}

}  // namespace detail
}  // namespace skewframe
