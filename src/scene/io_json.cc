// The JSON boundary of the scene format: parsing with positions and paths in errors,
// and the atomic file writes.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "scene/io.h"
#include "scene/io_internal.h"

namespace holistic {

namespace {

using io_detail::kMaxBytes;
using io_detail::kMaxDepth;
using nlohmann::json;

std::string join_message(const std::string& file, const std::string& path,
                         const std::string& reason) {
  return path.empty() ? file + ": " + reason : file + ": " + path + ": " + reason;
}

// 1-based line and column of byte `index` of `text` (the end of the text counts as a
// position, for errors at the end of input).
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t index) {
  index = std::min(index, text.size());
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < index; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, index - line_start + 1};
}

// Builds the document like nlohmann's own DOM parser, but remembers where it is, so
// errors the parser only reports as a byte offset (a number overflowing a double) or
// does not report at all (duplicate keys) name their JSON path; and stops at kMaxDepth.
class TrackingSax {
 public:
  explicit TrackingSax(const std::vector<io_detail::ArrayLimit>& limits) : limits_(limits) {}

  json root;
  std::string error_path;    // where parsing stopped
  std::string error_reason;  // set for errors found here rather than by the parser
  std::size_t error_position = 0;
  int error_id = 0;
  std::string error_what, error_token;

  bool null() { return add(json(nullptr)); }
  bool boolean(bool v) { return add(json(v)); }
  bool number_integer(json::number_integer_t v) { return add(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return add(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return add(json(v)); }
  bool string(json::string_t& v) { return add(json(std::move(v))); }
  bool binary(json::binary_t& v) { return add(json::binary(std::move(v))); }

  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    if (stack_.back()->contains(k)) {
      error_path = io_detail::path_join(here(), k);
      error_reason = "duplicate key \"" + k + "\"";
      return false;
    }
    key_ = k;
    key_pending_ = true;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) {
    error_path = current_child_path();
    error_position = position;
    error_id = ex.id;
    error_what = ex.what();
    error_token = last_token;
    return false;
  }

 private:
  std::vector<json*> stack_;        // open containers, outermost first
  std::vector<std::string> paths_;  // JSON path of each open container
  std::string key_;                 // the last key read in the innermost object
  bool key_pending_ = false;        // key_ is still waiting for its value

  std::string here() const { return paths_.empty() ? std::string() : paths_.back(); }

  // Path of the value about to be added to the innermost container.
  std::string current_child_path() const {
    if (stack_.empty()) return "";
    if (stack_.back()->is_array()) return io_detail::path_join(here(), stack_.back()->size());
    // Between members (a stray comma, a missing key) the object itself is the place.
    return key_pending_ ? io_detail::path_join(here(), key_) : here();
  }

  json* insert(json&& value) {
    if (stack_.empty()) {
      root = std::move(value);
      return &root;
    }
    json& parent = *stack_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(value));
      return &parent.back();
    }
    json& slot = parent[key_];
    key_pending_ = false;
    slot = std::move(value);
    return &slot;
  }

  // False (and the error set) when the innermost container is a limited array that is full.
  bool room_for_one_more() {
    if (stack_.empty() || max_size_.back() == 0 || stack_.back()->size() < max_size_.back()) return true;
    error_path = here();
    error_reason = "more than " + std::to_string(max_size_.back()) + " " + limit_what_.back() +
                   "; a document holds at most " + std::to_string(max_size_.back());
    return false;
  }

  bool add(json&& value) {
    if (!room_for_one_more()) return false;
    insert(std::move(value));
    return true;
  }

  bool open(json&& container) {
    if (!room_for_one_more()) return false;
    const std::string path = current_child_path();
    if (stack_.size() >= kMaxDepth) {
      error_path = path;
      error_reason = "nested deeper than " + std::to_string(kMaxDepth) + " levels";
      return false;
    }
    std::size_t max_size = 0;
    std::string what;
    if (container.is_array())
      for (const io_detail::ArrayLimit& l : limits_)
        if (path == l.path) max_size = l.max_size, what = l.what;
    stack_.push_back(insert(std::move(container)));
    paths_.push_back(path);
    max_size_.push_back(max_size);
    limit_what_.push_back(std::move(what));
    return true;
  }

  bool close() {
    stack_.pop_back();
    paths_.pop_back();
    max_size_.pop_back();
    limit_what_.pop_back();
    return true;
  }

  const std::vector<io_detail::ArrayLimit>& limits_;
  std::vector<std::size_t> max_size_;    // per open container: its limit, 0 for none
  std::vector<std::string> limit_what_;  // per open container: what its elements are
};

}  // namespace

InputError::InputError(std::string file, std::string json_path, std::string reason)
    : std::runtime_error(join_message(file, json_path, reason)),
      file_(std::move(file)),
      json_path_(std::move(json_path)),
      reason_(std::move(reason)) {}

namespace io_detail {

std::string path_join(const std::string& path, std::string_view key) {
  std::string out = path;
  out += '/';
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string path_join(const std::string& path, std::size_t index) {
  return path + "/" + std::to_string(index);
}

std::string format_number(double value) {
  std::ostringstream s;
  s.precision(10);
  s << value;
  return s.str();
}

namespace {

// The InputError for a failed parse; `line_column_at` turns a byte offset into a 1-based
// line and column (from the text, or by reading a file again up to that offset).
template <typename LineColumn>
[[noreturn]] void throw_parse_error(const TrackingSax& sax, const std::string& file,
                                    LineColumn&& line_column_at) {
  if (!sax.error_reason.empty()) throw InputError(file, sax.error_path, sax.error_reason);
  if (sax.error_id == 406) {
    // nlohmann reports the position after the literal; the message points at its start.
    const std::size_t start =
        sax.error_position - std::min(sax.error_position, sax.error_token.size());
    const auto [line, column] = line_column_at(start);
    throw InputError(file, sax.error_path,
                     "number is not finite: " + sax.error_token +
                         " is too large for a double (line " + std::to_string(line) + ", column " +
                         std::to_string(column) + ")");
  }
  // The parser counts the offending character as read.
  const auto [line, column] = line_column_at(sax.error_position == 0 ? 0 : sax.error_position - 1);
  // Keep nlohmann's description of what it expected, without its own prefix.
  std::string detail = sax.error_what;
  if (auto p = detail.find(": "); p != std::string::npos) detail = detail.substr(p + 2);
  // nlohmann quotes what it last read, which for a binary file (a photo given as a
  // document) is raw bytes: shown as \xNN, the message stays printable and valid UTF-8.
  std::string printable;
  for (const unsigned char c : detail) {
    if (c >= 0x20 && c < 0x7F) {
      printable += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      printable += hex;
    }
  }
  detail = printable;
  std::string reason = "not valid JSON at line " + std::to_string(line) + ", column " +
                       std::to_string(column) + ": " + detail;
  if (!sax.error_path.empty()) reason += " (near " + sax.error_path + ")";
  throw InputError(file, "", reason);
}

// A read-only view of a file's stream buffer that ends after `limit` bytes, so a pipe or
// special file cannot make the parser read without bound.
class BoundedBuf : public std::streambuf {
 public:
  BoundedBuf(std::streambuf* source, std::size_t limit) : source_(source), left_(limit) {}
  bool hit_limit() const { return hit_limit_; }

 protected:
  int_type underflow() override {
    if (left_ == 0) {
      if (!traits_type::eq_int_type(source_->sgetc(), traits_type::eof())) hit_limit_ = true;
      return traits_type::eof();
    }
    const std::streamsize n =
        source_->sgetn(buf_, static_cast<std::streamsize>(std::min(sizeof buf_, left_)));
    if (n <= 0) return traits_type::eof();
    left_ -= static_cast<std::size_t>(n);
    setg(buf_, buf_, buf_ + n);
    return traits_type::to_int_type(buf_[0]);
  }

 private:
  std::streambuf* source_;
  std::size_t left_;
  bool hit_limit_ = false;
  char buf_[1 << 16];
};

void check_input_path(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, "", "cannot open: no such file");
  if (fs::is_directory(st)) throw InputError(path, "", "cannot open: is a directory");
  if (fs::is_regular_file(st)) {
    const auto size = fs::file_size(path, ec);
    if (!ec && size > kMaxBytes) {
      throw InputError(path, "",
                       "file is larger than " + std::to_string(kMaxBytes >> 20) + " MiB (" +
                           std::to_string(size) + " bytes)");
    }
  }
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& file,
                     const std::vector<ArrayLimit>& limits) {
  if (text.size() > kMaxBytes) {
    throw InputError(file, "",
                     "input is larger than " + std::to_string(kMaxBytes >> 20) + " MiB (" +
                         std::to_string(text.size()) + " bytes)");
  }
  TrackingSax sax(limits);
  if (json::sax_parse(text, &sax)) return std::move(sax.root);
  throw_parse_error(sax, file, [&](std::size_t i) { return line_column(text, i); });
}

json parse_json_file(const std::string& path, const std::vector<ArrayLimit>& limits) {
  check_input_path(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  // Parsed as it is read: a document refused early (too deep, too many objects) costs
  // only the bytes up to the refusal.
  BoundedBuf bounded(in.rdbuf(), kMaxBytes);
  std::istream stream(&bounded);
  TrackingSax sax(limits);
  const bool ok = json::sax_parse(stream, &sax);
  if (bounded.hit_limit())
    throw InputError(path, "", "input is larger than " + std::to_string(kMaxBytes >> 20) + " MiB");
  if (in.bad()) throw InputError(path, "", "read error");
  if (ok) return std::move(sax.root);
  // Line and column only matter for the message: read the file again up to the offset.
  throw_parse_error(sax, path, [&](std::size_t index) {
    std::ifstream again(path, std::ios::binary);
    std::string head(index, '\0');
    again.read(head.data(), static_cast<std::streamsize>(index));
    head.resize(static_cast<std::size_t>(std::max<std::streamsize>(again.gcount(), 0)));
    return line_column(head, index);
  });
}

}  // namespace io_detail

namespace {

// The lists are refused while parsing, so an oversized document costs no more than its
// first kMaxSceneObjects entries.
const std::vector<io_detail::ArrayLimit>& scene_array_limits() {
  static const std::vector<io_detail::ArrayLimit> limits = {
      {"/objects", static_cast<std::size_t>(kMaxSceneObjects), "objects"},
      {"/humans", static_cast<std::size_t>(kMaxSceneHumans), "people"}};
  return limits;
}

}  // namespace

Scene parse_scene_text(const std::string& text, const std::string& file) {
  return parse_scene_json(io_detail::parse_json_text(text, file, scene_array_limits()), file);
}

nlohmann::json parse_json_document(const std::string& text, const std::string& file) {
  return io_detail::parse_json_text(text, file);
}

nlohmann::json parse_json_document_file(const std::string& path) { return io_detail::parse_json_file(path); }

Scene read_scene_file(const std::string& path) {
  return parse_scene_json(io_detail::parse_json_file(path, scene_array_limits()), path);
}

std::string read_input_file(const std::string& path) {
  io_detail::check_input_path(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  // Read at most one byte past the limit, so a pipe or special file cannot make us
  // buffer without bound; parse_json_text then reports the size.
  std::string text;
  std::vector<char> buf(1 << 16);
  while (in && text.size() <= kMaxBytes) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    text.append(buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(path, "", "read error");
  if (text.size() > kMaxBytes) {
    throw InputError(path, "",
                     "input is larger than " + std::to_string(kMaxBytes >> 20) + " MiB");
  }
  return text;
}

namespace {

// Writes text to a fresh temporary file beside `path` and returns its name; with
// Sync::kToDisk the data are on disk (fsync) before it returns, so a later rename makes
// it visible whole even after a crash. On failure nothing is left behind and
// std::runtime_error names the path.
std::string stage_text(const std::string& path, const std::string& text, Sync sync) {
  // Unique per process and per call, so concurrent writers never share a temp file.
  static std::atomic<unsigned> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  auto fail = [&](const std::string& what, int err) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + what + ": " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    // Nothing was created, so there is nothing to remove.
    throw std::runtime_error("cannot write " + path + ": cannot create " + tmp + ": " +
                             std::strerror(err));
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail("write failed", err);
    }
    done += static_cast<std::size_t>(n);
  }
  // Data on disk before the rename makes it visible: a crash leaves old or new, whole.
  if (sync == Sync::kToDisk && ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail("fsync failed", err);
  }
  if (::close(fd) != 0) fail("close failed", errno);
  return tmp;
}

}  // namespace

void write_text_atomic(const std::string& path, const std::string& text, Sync sync) {
  const std::string tmp = stage_text(path, text, sync);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": rename failed: " + std::strerror(err));
  }
}

void write_texts_atomic(const std::vector<std::pair<std::string, std::string>>& files, Sync sync) {
  std::vector<std::string> staged;
  try {
    for (const auto& [path, text] : files) staged.push_back(stage_text(path, text, sync));
  } catch (...) {
    for (const std::string& tmp : staged) ::unlink(tmp.c_str());
    throw;
  }
  // Every file is on disk; only renames are left, which fail on a vanished folder at most.
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(staged[i].c_str(), files[i].first.c_str()) != 0) {
      const int err = errno;
      for (std::size_t j = i; j < staged.size(); ++j) ::unlink(staged[j].c_str());
      throw std::runtime_error("cannot write " + files[i].first + ": rename failed: " + std::strerror(err));
    }
  }
}

namespace {

bool is_flat_array(const nlohmann::json& j) {
  if (!j.is_array() || j.size() > 32) return false;
  for (const auto& e : j)
    if (e.is_structured()) return false;
  return true;
}

// Arrays of numbers (a point, a box, a matrix row) on one line; everything else
// indented as dump(2) would, keys in dump's order.
void dump_readable(const nlohmann::json& j, int indent, std::string* out) {
  const auto scalar = [](const nlohmann::json& v) {
    return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  };
  const std::string pad(indent + 2, ' '), close_pad(indent, ' ');
  if (j.is_object()) {
    if (j.empty()) {
      *out += "{}";
      return;
    }
    *out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) *out += ",\n";
      first = false;
      *out += pad + nlohmann::json(it.key()).dump() + ": ";
      dump_readable(it.value(), indent + 2, out);
    }
    *out += "\n" + close_pad + "}";
  } else if (j.is_array()) {
    if (is_flat_array(j)) {
      *out += "[";
      for (size_t k = 0; k < j.size(); ++k) *out += (k ? ", " : "") + scalar(j[k]);
      *out += "]";
      return;
    }
    *out += "[";
    for (size_t k = 0; k < j.size(); ++k) {
      *out += (k ? ",\n" : "\n") + pad;
      dump_readable(j[k], indent + 2, out);
    }
    *out += j.empty() ? "]" : "\n" + close_pad + "]";
  } else {
    *out += scalar(j);
  }
}

}  // namespace

std::string scene_to_text(const Scene& scene) {
  std::string text;
  dump_readable(scene_to_json(scene), 0, &text);
  return text + "\n";
}

void write_scene_file(const std::string& path, const Scene& scene, Sync sync) {
  // Serialise fully before touching the file system, so a scene that cannot be written
  // (a non-finite number) leaves nothing behind.
  write_text_atomic(path, scene_to_text(scene), sync);
}

}  // namespace holistic
