// A small JSON writer (objects, arrays, numbers, strings, booleans, null)
// with deterministic formatting: keys in insertion order, doubles printed
// with up to 10 significant digits (enough for metrics, stable across runs).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace apfsim::app {

class JsonWriter {
 public:
  JsonWriter& begin_object() { open('{'); return *this; }
  JsonWriter& end_object() { close('}'); return *this; }
  JsonWriter& begin_array() { open('['); return *this; }
  JsonWriter& end_array() { close(']'); return *this; }

  JsonWriter& key(const std::string& k) {
    comma();
    indent();
    out_ << quote(k) << ": ";
    after_key_ = true;
    return *this;
  }
  JsonWriter& value(double v) {
    pre_value();
    if (!std::isfinite(v)) {
      out_ << "null";
    } else {
      std::ostringstream os;
      os.precision(10);
      os << v;
      out_ << os.str();
    }
    return *this;
  }
  JsonWriter& value(int v) { pre_value(); out_ << v; return *this; }
  JsonWriter& value(std::int64_t v) { pre_value(); out_ << v; return *this; }
  JsonWriter& value(std::uint64_t v) { pre_value(); out_ << v; return *this; }
  JsonWriter& value(bool v) { pre_value(); out_ << (v ? "true" : "false"); return *this; }
  JsonWriter& value(const std::string& v) { pre_value(); out_ << quote(v); return *this; }
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  JsonWriter& null() { pre_value(); out_ << "null"; return *this; }
  JsonWriter& value(const std::optional<double>& v) { return v ? value(*v) : null(); }
  template <typename Vec>
  JsonWriter& vec3(const Vec& v) {
    pre_value();
    std::ostringstream os;
    os.precision(10);
    os << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
    out_ << os.str();
    return *this;
  }
  // Inserts pre-formatted JSON (e.g. another document) as a value.
  JsonWriter& raw(const std::string& json) { pre_value(); out_ << json; return *this; }

  std::string str() const { return out_.str() + "\n"; }

  static std::string quote(const std::string& s) {
    std::string r = "\"";
    for (unsigned char c : s) {
      switch (c) {
        case '"': r += "\\\""; break;
        case '\\': r += "\\\\"; break;
        case '\n': r += "\\n"; break;
        case '\r': r += "\\r"; break;
        case '\t': r += "\\t"; break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            r += buf;
          } else {
            r += static_cast<char>(c);
          }
      }
    }
    return r + "\"";
  }

 private:
  void open(char c) {
    pre_value();
    out_ << c;
    first_.push_back(true);
  }
  void close(char c) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) {
      out_ << "\n";
      indent();
    }
    out_ << c;
  }
  void comma() {
    if (first_.empty()) return;
    if (!first_.back()) out_ << ",";
    out_ << "\n";
    first_.back() = false;
  }
  void pre_value() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_.empty()) {
      comma();
      indent();
    }
  }
  void indent() { out_ << std::string(2 * first_.size(), ' '); }

  std::ostringstream out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

}  // namespace apfsim::app
