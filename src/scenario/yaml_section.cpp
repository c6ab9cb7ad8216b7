#include "scenario/yaml_section.hpp"
#include "scenario/text_util.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace apfsim::scenario::detail {

std::string fmt(double v) {
  if (std::isfinite(v) && std::floor(v) == v && std::abs(v) <= 9007199254740992.0) {
    return std::to_string(static_cast<std::int64_t>(v));  // whole numbers exactly, never 9.00719925474e+15
  }
  std::ostringstream os;
  os << std::setprecision(12) << v;
  return os.str();
}

// A value from the file as shown in a message: control characters escaped
// (messages are one line), long values cut at a UTF-8 boundary.
std::string shown(const std::string& s, size_t max_bytes) {
  std::string out;
  const size_t n = std::min(s.size(), max_bytes);
  size_t cut = n;
  if (n < s.size()) {
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // not mid-character
  }
  for (size_t i = 0; i < cut; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (cut < s.size()) out += "...";
  return out;
}

std::string got(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return ", got a list";
    case YAML::NodeType::Map: return ", got a mapping";
    case YAML::NodeType::Null: return ", got nothing";
    case YAML::NodeType::Scalar: return ", got '" + shown(n.Scalar()) + "'";
    default: return "";
  }
}

Section::Section(const std::string& file, const std::string& path, const YAML::Node& node,
                 const std::string& expected)
    : file_(file), path_(path), node_(node) {
  if (!node_.IsMap()) fail(path_, "expected " + expected + got(node_));
}

void Section::fail(const std::string& key, const std::string& what) const {
  throw ReadError(file_ + ": " + (key.empty() ? std::string("(top level)") : key) + ": " + what);
}

std::string Section::key(const std::string& k) const {
  return path_.empty() ? shown(k, 60) : path_ + "." + shown(k, 60);
}

bool Section::has(const std::string& k) {
  known_.insert(k);
  return static_cast<bool>(node_[k]) && !node_[k].IsNull();
}

YAML::Node Section::raw(const std::string& k) {
  known_.insert(k);
  return node_[k];
}

Section Section::section(const std::string& k, bool required) {
  if (!has(k)) {
    if (required) fail(key(k), "required section missing");
    return Section(file_, key(k), YAML::Node(YAML::NodeType::Map));
  }
  return Section(file_, key(k), node_[k]);
}

std::string Section::str(const std::string& k, const std::string& def, bool required) {
  if (!has(k)) {
    if (required) fail(key(k), "required key missing");
    return def;
  }
  const YAML::Node n = node_[k];
  if (!n.IsScalar()) fail(key(k), "expected a string" + got(n));
  return n.Scalar();
}

namespace {
std::string one_of(const std::vector<std::string>& options) {
  std::string all;
  for (const auto& o : options) all += (all.empty() ? "" : " | ") + o;
  return all;
}
}  // namespace

std::string Section::choice(const std::string& k, const std::string& def, const std::vector<std::string>& options) {
  const std::string v = str(k, def);
  if (std::find(options.begin(), options.end(), v) == options.end()) {
    fail(key(k), "expected one of " + one_of(options) + ", got '" + shown(v) + "'");
  }
  return v;
}

std::string Section::choice(const std::string& k, const std::vector<std::string>& options) {
  if (!has(k)) fail(key(k), "required key missing");
  const YAML::Node n = node_[k];
  if (!n.IsScalar()) fail(key(k), "expected one of " + one_of(options) + got(n));
  return choice(k, "", options);
}

bool Section::boolean(const std::string& k, bool def) {
  if (!has(k)) return def;
  const YAML::Node n = node_[k];
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key(k), "expected true or false" + got(n));
  return v;
}

double Section::number(const std::string& k, double def, double lo, double hi, bool lo_open, bool required) {
  if (!has(k)) {
    if (required) fail(key(k), "required key missing");
    return def;
  }
  return check_number(key(k), node_[k], lo, hi, lo_open);
}

std::int64_t Section::integer(const std::string& k, std::int64_t def, std::int64_t lo, std::int64_t hi,
                              bool required) {
  if (!has(k)) {
    if (required) fail(key(k), "required key missing");
    return def;
  }
  const YAML::Node n = node_[k];
  const double v = check_number(key(k), n, static_cast<double>(lo), static_cast<double>(hi), false);
  if (std::floor(v) != v) fail(key(k), "expected a whole number, got " + shown(n.Scalar()));
  // Written as digits, the integer is read exactly: as a double, 2^53 + 1
  // rounds to 2^53 and would pass the range check as another number
  // (test Schema.GivenEachNumberKeyWhenSetBeyondItsRangeThenOneLineNamingTheKey).
  const std::string& text = n.Scalar();
  std::int64_t exact = 0;
  const char* first = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(first, text.data() + text.size(), exact);
  if (end == text.data() + text.size()) {
    if (ec != std::errc() || exact > hi) fail(key(k), "must be <= " + std::to_string(hi) + ", got " + shown(text));
    if (exact < lo) fail(key(k), "must be >= " + std::to_string(lo) + ", got " + shown(text));
    return exact;
  }
  return static_cast<std::int64_t>(v);
}

Vec3 Section::vec3(const std::string& k, const Vec3& def, double lo, double hi, bool lo_open, bool required) {
  if (!has(k)) {
    if (required) fail(key(k), "required key missing");
    return def;
  }
  return check_vec3(key(k), node_[k], lo, hi, lo_open);
}

Vec3 Section::axes(const std::string& k, const Vec3& def, double lo, double hi, bool lo_open) {
  if (!has(k)) return def;
  const YAML::Node n = node_[k];
  if (n.IsSequence()) return check_vec3(key(k), n, lo, hi, lo_open);
  if (!n.IsScalar()) fail(key(k), "expected a number or a list of 3 numbers" + got(n));
  return Vec3::Constant(check_number(key(k), n, lo, hi, lo_open));
}

std::vector<double> Section::list(const std::string& k, size_t n, const std::string& what, double lo, double hi,
                                  bool lo_open) {
  if (!has(k)) fail(key(k), "required key missing");
  const YAML::Node v = node_[k];
  if (!v.IsSequence()) fail(key(k), "expected " + what + got(v));
  if (v.size() != n) fail(key(k), "expected " + what + ", got " + std::to_string(v.size()) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) {
    out.push_back(check_number(key(k) + "[" + std::to_string(i) + "]", v[i], lo, hi, lo_open));
  }
  return out;
}

void Section::range(const std::string& k, double* mn, double* mx, double lo, double hi) {
  if (!has(k)) return;
  const auto v = list(k, 2, "[min, max]", lo, hi, true);
  if (v[1] < v[0]) fail(key(k), "max " + fmt(v[1]) + " is below min " + fmt(v[0]));
  *mn = v[0];
  *mx = v[1];
}

double Section::check_number(const std::string& where, const YAML::Node& n, double lo, double hi,
                             bool lo_open) const {
  if (!n.IsScalar()) fail(where, "expected a number" + got(n));
  double v = 0.0;
  const std::string& s = n.Scalar();
  if (!YAML::convert<double>::decode(n, v)) fail(where, "expected a number, got '" + shown(s) + "'");
  if (!std::isfinite(v)) fail(where, "must be a finite number, got " + shown(s));
  if (lo_open ? !(v > lo) : !(v >= lo)) {
    fail(where, "must be " + std::string(lo_open ? "> " : ">= ") + fmt(lo) + ", got " + shown(s));
  }
  if (!(v <= hi)) fail(where, "must be <= " + fmt(hi) + ", got " + shown(s));
  return v;
}

Vec3 Section::check_vec3(const std::string& where, const YAML::Node& n, double lo, double hi, bool lo_open) const {
  if (!n.IsSequence()) fail(where, "expected a list of 3 numbers" + got(n));
  if (n.size() != 3) fail(where, "expected 3 numbers, got " + std::to_string(n.size()));
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = check_number(where + "[" + std::to_string(i) + "]", n[i], lo, hi, lo_open);
  return v;
}

void Section::finish() const {
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail(path_, "keys must be plain strings");
    const std::string k = kv.first.Scalar();
    if (known_.count(k)) continue;
    std::string best;
    size_t best_d = 1000;
    const size_t allowed = std::max<size_t>(2, k.size() / 3);
    for (const auto& cand : known_) {
      const size_t len_gap = k.size() > cand.size() ? k.size() - cand.size() : cand.size() - k.size();
      if (len_gap > allowed) continue;  // the distance is at least the length difference
      const size_t d = text::edit_distance(k, cand);
      if (d < best_d) {
        best_d = d;
        best = cand;
      }
    }
    if (k == "<<") fail(key(k), "YAML merge keys ('<<') are not supported; write the keys out");
    std::string msg = "unknown key";
    if (!best.empty() && best_d <= allowed) msg += " (did you mean '" + best + "'?)";
    fail(key(k), msg);
  }
}

Status one_line_error(const std::string& message) {
  std::string m;
  for (const char c : message) {
    if (c == '\n') {
      m += "\\n";
    } else if (c == '\r') {
      m += "\\r";
    } else if (static_cast<unsigned char>(c) < 0x20 && c != '\t') {
      m += ' ';
    } else {
      m += c;
    }
  }
  if (m.size() > 4000) m = m.substr(0, 4000) + "...";
  return Status::Error(Status::Code::kInvalidInput, m);
}

}  // namespace apfsim::scenario::detail
