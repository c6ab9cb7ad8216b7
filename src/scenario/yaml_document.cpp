// The checks every YAML file apfsim reads gets before yaml-cpp builds a node:
// UTF-8 text, one document, no duplicate keys, no alias cycles or bombs,
// bounded depth and size. See yaml_document.hpp.
#include "scenario/yaml_document.hpp"

#include "scenario/scenario.hpp"  // limits
#include "scenario/yaml_section.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace apfsim::scenario::detail {

namespace {

std::string line_of(const std::string& text, size_t offset) {
  return std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

std::string hex_byte(unsigned char c) {
  static const char* hex = "0123456789ABCDEF";
  return std::string("0x") + hex[c >> 4] + hex[c & 15];
}

// YAML streams are Unicode text; apfsim reads UTF-8 only. Returns "" or the
// problem.
std::string check_encoding(const std::string& t) {
  const auto* b = reinterpret_cast<const unsigned char*>(t.data());
  const size_t n = t.size();
  if ((n >= 2 && ((b[0] == 0xFE && b[1] == 0xFF) || (b[0] == 0xFF && b[1] == 0xFE))) ||
      (n >= 4 && b[0] == 0 && b[1] == 0 && b[2] == 0xFE && b[3] == 0xFF)) {
    return "encoded as UTF-16 or UTF-32; save it as UTF-8";
  }
  size_t i = 0;
  while (i < n) {
    const unsigned char c = b[i];
    if (c < 0x80) {
      if (c == 0) return "contains a NUL byte at line " + line_of(t, i) + "; not a text file";
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
        return "contains the control character " + hex_byte(c) + " at line " + line_of(t, i) + "; not a text file";
      }
      ++i;
      continue;
    }
    size_t len = 0;
    unsigned cp = 0;
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
      cp = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      cp = c & 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      cp = c & 0x07;
    }
    bool ok = len != 0 && i + len <= n;
    for (size_t k = 1; ok && k < len; ++k) {
      ok = (b[i + k] & 0xC0) == 0x80;
      cp = (cp << 6) | (b[i + k] & 0x3F);
    }
    // Overlong forms, UTF-16 surrogates and code points past U+10FFFF.
    if (ok && ((len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)))) {
      ok = false;
    }
    if (!ok) return "not UTF-8 text (invalid byte " + hex_byte(c) + " at line " + line_of(t, i) + ")";
    i += len;
  }
  return "";
}

// A hint for parse errors caused by tab indentation (YAML forbids it).
std::string tab_hint(const std::string& text, int error_line0) {
  size_t line = 0;
  bool at_start = true;
  for (size_t i = 0; i < text.size() && static_cast<int>(line) <= error_line0; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      at_start = true;
    } else if (at_start && c == '\t') {
      return " (line " + std::to_string(line + 1) + " is indented with a tab; YAML indentation must use spaces)";
    } else if (c != ' ') {
      at_start = false;
    }
  }
  return "";
}

// A first pass over the parser's events, before any node is built: rejects
// what yaml-cpp would accept silently or pay dearly for (duplicate keys,
// several documents, alias cycles and bombs, deep nesting, huge documents).
class PreCheck final : public YAML::EventHandler {
 public:
  PreCheck(std::string file, std::string base, std::string what)
      : file_(std::move(file)), base_(std::move(base)), what_(std::move(what)) {}

  void OnDocumentStart(const YAML::Mark& m) override {
    if (++documents_ > 1) {
      fail("(file)", "holds more than one YAML document (the second starts at line " + std::to_string(m.line + 1) +
                         "); " + what_ + " is a single document");
    }
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& m, YAML::anchor_t anchor) override { leaf(m, anchor, nullptr); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    leaf(m, anchor, &value);
  }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t anchor) override {
    const auto it = anchors_.find(anchor);
    if (it == anchors_.end()) fail(child_path(), "alias to an unknown anchor");  // yaml-cpp throws first
    const Anchor& a = it->second;
    const std::string where = enter(m, a.is_scalar ? &a.scalar : nullptr);
    if (a.open) fail(where, "alias refers to a node that contains it (a recursive alias)");
    add(a.size, where, true);
  }

  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    begin(m, anchor, false);
  }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    begin(m, anchor, true);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapEnd() override { end(); }

 private:
  struct Frame {
    bool map = false;
    size_t children = 0;
    std::string path;
    std::string key;  // current key (maps)
    std::unordered_map<std::string, int> key_lines;
    size_t size = 1;  // nodes, aliases expanded
    YAML::anchor_t anchor = 0;
  };
  struct Anchor {
    size_t size = 1;
    bool open = false;  // its collection is still being read
    bool is_scalar = false;
    std::string scalar;
  };

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ReadError(file_ + ": " + (key.empty() ? std::string("(top level)") : key) + ": " + what);
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  std::string child_path() const {
    if (frames_.empty()) return base_;
    const Frame& f = frames_.back();
    return f.map ? join(f.path, f.key) : f.path + "[" + std::to_string(f.children) + "]";
  }

  // A node starts in the current collection: its key path, and for keys
  // (`scalar` is the key text, if a scalar) the duplicate check.
  std::string enter(const YAML::Mark& m, const std::string* scalar) {
    if (frames_.empty()) return base_;
    Frame& f = frames_.back();
    const size_t i = f.children++;
    if (!f.map) return f.path + "[" + std::to_string(i) + "]";
    if (i % 2 == 0) {
      f.key = scalar ? shown(*scalar, 60) : std::string("(complex key)");
      if (scalar) {
        const auto [it, inserted] = f.key_lines.emplace(*scalar, m.line + 1);
        if (!inserted) {
          fail(join(f.path, f.key), "duplicate key (first at line " + std::to_string(it->second) +
                                        ", again at line " + std::to_string(m.line + 1) + ")");
        }
      }
    }
    return join(f.path, f.key);
  }

  // Counts n nodes; `to_parent` is false for a collection's own node, which
  // reaches its parent with the collection's size at its end.
  void add(size_t n, const std::string& where, bool alias, bool to_parent = true) {
    total_ += n;
    if (total_ > limits::kMaxNodes) {
      fail(where, alias ? "aliases expand the document to more than " + std::to_string(limits::kMaxNodes) +
                              " nodes (an alias bomb?)"
                        : "the document has more than " + std::to_string(limits::kMaxNodes) +
                              " nodes; not " + what_);
    }
    if (to_parent && !frames_.empty()) frames_.back().size += n;
  }

  void leaf(const YAML::Mark& m, YAML::anchor_t anchor, const std::string* scalar) {
    const std::string where = enter(m, scalar);
    add(1, where, false);
    if (anchor != YAML::NullAnchor) {
      Anchor& a = anchors_[anchor];
      a = Anchor{};
      a.is_scalar = scalar != nullptr;
      if (scalar) a.scalar = *scalar;
    }
  }

  void begin(const YAML::Mark& m, YAML::anchor_t anchor, bool map) {
    std::string where = enter(m, nullptr);
    if (static_cast<int>(frames_.size()) >= limits::kMaxDepth) {
      // The whole path would be dozens of "[0]"s: name the top-level key.
      const Frame& root = frames_[0];
      const std::string top = root.map ? join(root.path, root.key) : root.path.empty() ? "(file)" : root.path;
      fail(top, "nested more than " + std::to_string(limits::kMaxDepth) + " levels deep (line " +
                    std::to_string(m.line + 1) + ")");
    }
    add(1, where, false, false);
    Frame f;
    f.map = map;
    f.path = std::move(where);
    f.anchor = anchor;
    frames_.push_back(std::move(f));
    if (anchor != YAML::NullAnchor) {
      Anchor& a = anchors_[anchor];
      a = Anchor{};
      a.open = true;
    }
  }

  void end() {
    if (frames_.empty()) return;
    Frame f = std::move(frames_.back());
    frames_.pop_back();
    if (f.anchor != YAML::NullAnchor) {
      Anchor& a = anchors_[f.anchor];
      a.open = false;
      a.size = f.size;
    }
    if (!frames_.empty()) frames_.back().size += f.size;
  }

  std::string file_;
  std::string base_;
  std::string what_;
  int documents_ = 0;
  size_t total_ = 0;
  std::vector<Frame> frames_;
  std::unordered_map<YAML::anchor_t, Anchor> anchors_;
};

}  // namespace

std::string too_large_problem(const std::string& what) {
  return "larger than " + std::to_string(limits::kMaxFileBytes >> 20) + " MiB, not " + what;
}

std::string read_yaml_file(const std::string& path, const std::string& not_found) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ReadError(path + ": (file): " + not_found);
  if (fs::is_directory(path, ec)) throw ReadError(path + ": (file): is a directory, expected a YAML file");
  if (!fs::is_regular_file(path, ec)) throw ReadError(path + ": (file): not a regular file, expected a YAML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReadError(path + ": (file): cannot be read");
  // Never read more than the limit plus one byte, whatever the file claims.
  const std::uintmax_t size = fs::file_size(path, ec);
  std::string text(ec ? limits::kMaxFileBytes + 1 : std::min<std::uintmax_t>(size + 1, limits::kMaxFileBytes + 1), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ReadError(path + ": (file): cannot be read");
  text.resize(static_cast<size_t>(in.gcount()));
  return text;
}

YAML::Node parse_checked(const std::string& text, const std::string& file, const std::string& base,
                         const std::string& where, const std::string& not_valid, const std::string& what) {
  if (const std::string e = check_encoding(text); !e.empty()) throw ReadError(where + ": " + e);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    PreCheck check(file, base, what);
    while (parser.HandleNextDocument(check)) {
    }
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string msg = where + ": " + not_valid + ": " + shown(e.msg, 200);
    if (!e.mark.is_null()) msg += " at line " + std::to_string(e.mark.line + 1) + tab_hint(text, e.mark.line);
    throw ReadError(msg);
  }
}

}  // namespace apfsim::scenario::detail
