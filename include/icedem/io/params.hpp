// SPDX-License-Identifier: MIT
// One schema per parameter struct: command line and config-file parsing, range checks, help, config dumps.
// Over 600 lines because the schema's parts (value conversion per type, ranges, the visitor
// that collects keys, parsing, help and config dumps) share one private detail namespace; each
// part alone is short.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

// A parameter struct is an aggregate with defaults and one member template that lists its fields:
//
//   struct IceParams {
//     double thickness = 0.5;  ///< ice thickness, m
//     int n_layers = 4;        ///< particles through the thickness
//     template <class V> void describe(V& v) {
//       v("thickness", thickness, "m", io::above(0.0).upto(10.0), "ice thickness");
//       v("n_layers", n_layers, "-", io::range(1, 100), "particles through the thickness");
//     }
//   };
//
// Every function below (parse, validate, print_schema, write_config) reads that one list, so a key,
// its unit, its range and its help text cannot drift apart.

namespace icedem::io {

/// Bad parameter input: unknown key, malformed value, value out of range, unreadable config file.
/// The message names the key, the value given, what is allowed (with its unit) and where the
/// value came from (file:line, command-line argument, default value).
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {

/// Shortest decimal text that parses back to exactly the same double or float (std::to_chars).
template <class T>
std::string format_number(T x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, res.ptr);
}

}  // namespace detail

/// Interval of allowed values of a numeric parameter; each end is open, closed or absent (infinite).
/// Built by chaining, e.g. `io::above(0.0).upto(10.0)` is (0, 10]. Bounds are doubles, so integer
/// bounds are exact up to 2^53; an integer value is compared with them exactly (2^53 + 1 is
/// above a bound of 2^53, which it would not be as a double). NaN and infinities are never
/// inside a range.
class Range {
 public:
  /// The whole real line: every finite value.
  constexpr Range() = default;

  /// Same range with lower bound lo, lo itself excluded: (lo, ...
  [[nodiscard]] constexpr Range above(double lo) const { return with_lower(lo, false); }
  /// Same range with lower bound lo, lo itself allowed: [lo, ...
  [[nodiscard]] constexpr Range at_least(double lo) const { return with_lower(lo, true); }
  /// Same range with upper bound hi, hi itself excluded: ..., hi)
  [[nodiscard]] constexpr Range below(double hi) const { return with_upper(hi, false); }
  /// Same range with upper bound hi, hi itself allowed: ..., hi]
  [[nodiscard]] constexpr Range upto(double hi) const { return with_upper(hi, true); }

  /// True if x lies inside; false for NaN and infinities, which no physical parameter takes.
  [[nodiscard]] bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    const bool lo_ok = lo_closed_ ? x >= lo_ : x > lo_;
    const bool hi_ok = hi_closed_ ? x <= hi_ : x < hi_;
    return lo_ok && hi_ok;
  }

  /// True if the integer x lies inside, compared with the bounds exactly.
  template <std::integral I>
  [[nodiscard]] bool contains(I x) const {
    const double inf = std::numeric_limits<double>::infinity();
    const bool lo_ok = lo_ == -inf || (lo_closed_ ? compare(x, lo_) >= 0 : compare(x, lo_) > 0);
    const bool hi_ok = hi_ == inf || (hi_closed_ ? compare(x, hi_) <= 0 : compare(x, hi_) < 0);
    return lo_ok && hi_ok;
  }

  /// True if no finite value satisfies the range: a schema bug, reported when the schema is read.
  [[nodiscard]] bool empty() const {
    if (lo_ > hi_) return true;
    if (lo_ == hi_) return !(lo_closed_ && hi_closed_) || !std::isfinite(lo_);
    return false;
  }

  /// Lower bound (-inf when absent).
  [[nodiscard]] constexpr double lower() const { return lo_; }
  /// Upper bound (+inf when absent).
  [[nodiscard]] constexpr double upper() const { return hi_; }
  /// True if the lower bound itself is allowed.
  [[nodiscard]] constexpr bool lower_closed() const { return lo_closed_; }
  /// True if the upper bound itself is allowed.
  [[nodiscard]] constexpr bool upper_closed() const { return hi_closed_; }

  /// Interval notation followed by the unit, e.g. "(0, 10] m", "[1, inf)" (unit "" or "-" omitted).
  [[nodiscard]] std::string to_string(std::string_view unit = {}) const {
    std::string s;
    s += lo_closed_ ? '[' : '(';
    s += std::isinf(lo_) ? std::string("-inf") : detail::format_number(lo_);
    s += ", ";
    s += std::isinf(hi_) ? std::string("inf") : detail::format_number(hi_);
    s += hi_closed_ ? ']' : ')';
    if (!unit.empty() && unit != "-") {
      s += ' ';
      s += unit;
    }
    return s;
  }

 private:
  /// -1, 0 or 1 as the integer x lies below, at or above the finite bound b, exactly: b is
  /// compared with I's range first (2^digits is I's maximum + 1, exact in a double), then its
  /// floor, an integer in that range, with x in I.
  template <std::integral I>
  static int compare(I x, double b) {
    const double end = std::ldexp(1.0, std::numeric_limits<I>::digits);
    const double start = std::is_signed_v<I> ? -end : 0.0;
    if (b >= end) return -1;
    if (b < start) return 1;
    const double f = std::floor(b);
    const I fi = static_cast<I>(f);
    if (x != fi) return x < fi ? -1 : 1;
    return f == b ? 0 : -1;  // x is floor(b), below a b with a fraction
  }

  constexpr Range with_lower(double lo, bool closed) const {
    Range r = *this;
    r.lo_ = lo;
    r.lo_closed_ = closed;
    return r;
  }
  constexpr Range with_upper(double hi, bool closed) const {
    Range r = *this;
    r.hi_ = hi;
    r.hi_closed_ = closed;
    return r;
  }

  double lo_ = -std::numeric_limits<double>::infinity();
  double hi_ = std::numeric_limits<double>::infinity();
  bool lo_closed_ = false;
  bool hi_closed_ = false;
};

/// (lo, inf): strictly greater than lo.
[[nodiscard]] constexpr Range above(double lo) { return Range{}.above(lo); }
/// [lo, inf): lo or greater.
[[nodiscard]] constexpr Range at_least(double lo) { return Range{}.at_least(lo); }
/// (-inf, hi): strictly less than hi.
[[nodiscard]] constexpr Range below(double hi) { return Range{}.below(hi); }
/// (-inf, hi]: hi or less.
[[nodiscard]] constexpr Range upto(double hi) { return Range{}.upto(hi); }
/// [lo, hi]: both ends allowed (the usual choice for counts).
[[nodiscard]] constexpr Range range(double lo, double hi) { return Range{}.at_least(lo).upto(hi); }

/// Allowed values of a string parameter (an enumeration spelled as text, e.g. a backend name).
struct OneOf {
  /// The allowed spellings, matched exactly (case-sensitive).
  std::vector<std::string> values;

  /// True if s is one of the allowed values.
  [[nodiscard]] bool contains(std::string_view s) const {
    return std::find(values.begin(), values.end(), s) != values.end();
  }
  /// "one of {a, b, c}".
  [[nodiscard]] std::string to_string() const {
    std::string s = "one of {";
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i > 0) s += ", ";
      s += values[i];
    }
    return s + "}";
  }
};

/// The allowed values of a string parameter, e.g. `io::one_of({"serial", "omp", "cuda"})`.
[[nodiscard]] inline OneOf one_of(std::initializer_list<std::string_view> values) {
  OneOf o;
  for (auto v : values) o.values.emplace_back(v);
  return o;
}

/// What parse_args found: run with the parsed values, or the user asked for --help.
enum class ParseOutcome {
  run,   ///< every value parsed and validated; go ahead
  help,  ///< --help or -h was given; nothing was parsed, print the schema and stop
};

namespace detail {

/// Numeric parameter types: integers other than bool and char, float, double.
template <class T>
inline constexpr bool is_param_number = (std::is_integral_v<T> && !std::is_same_v<T, bool> &&
                                         !std::is_same_v<T, char> && !std::is_same_v<T, signed char> &&
                                         !std::is_same_v<T, unsigned char> && !std::is_same_v<T, char8_t> &&
                                         !std::is_same_v<T, char16_t> && !std::is_same_v<T, char32_t> &&
                                         !std::is_same_v<T, wchar_t>) ||
                                        std::is_same_v<T, float> || std::is_same_v<T, double>;

/// Every type a parameter may have.
template <class T>
inline constexpr bool is_param_type = is_param_number<T> || std::is_same_v<T, bool> || std::is_same_v<T, std::string>;

/// Type name shown in --help.
template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>)
    return "bool";
  else if constexpr (std::is_same_v<T, std::string>)
    return "string";
  else if constexpr (std::is_same_v<T, double>)
    return "double";
  else if constexpr (std::is_same_v<T, float>)
    return "float";
  else if constexpr (std::is_same_v<T, int>)
    return "int";
  else if constexpr (std::is_same_v<T, long>)
    return "long";
  else if constexpr (std::is_same_v<T, long long>)
    return "long long";
  else if constexpr (std::is_same_v<T, std::size_t>)
    return "size_t";
  else if constexpr (std::is_same_v<T, unsigned>)
    return "unsigned";
  else if constexpr (std::is_signed_v<T>)
    return "integer";
  else
    return "unsigned integer";
}

/// s without leading and trailing blanks (space, tab, CR, LF).
inline std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

inline std::string to_lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

/// True if a string value must be quoted in a config file to read back unchanged.
inline bool needs_quotes(std::string_view s) {
  return s.empty() || s != trim(s) || s.find_first_of("#\"") != std::string_view::npos;
}

/// Config-file spelling of a string value: quoted (with \" and \\ escapes) only where needed.
inline std::string quote_if_needed(std::string_view s) {
  if (!needs_quotes(s)) return std::string(s);
  std::string r = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    r += c;
  }
  return r + "\"";
}

/// Text of a value as --help and write_config show it; numbers round-trip exactly.
template <class T>
std::string format_value(const T& v) {
  if constexpr (std::is_same_v<T, bool>)
    return v ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>)
    return quote_if_needed(v);
  else if constexpr (std::is_floating_point_v<T>)
    return format_number(v);
  else
    return std::to_string(v);
}

/// Parses text into out; returns the reason it is malformed, or nothing on success. The unit is
/// only used to recognise a value typed with its unit ("0.5 m"), a common slip worth naming.
template <class T>
std::optional<std::string> parse_value(std::string_view text, T& out, std::string_view unit) {
  if constexpr (std::is_same_v<T, std::string>) {
    out = std::string(text);
    return std::nullopt;
  } else if constexpr (std::is_same_v<T, bool>) {
    const std::string t = to_lower(trim(text));
    if (t == "true" || t == "1" || t == "yes" || t == "on") {
      out = true;
    } else if (t == "false" || t == "0" || t == "no" || t == "off") {
      out = false;
    } else {
      return std::string("expected true or false (also accepted: 1/0, yes/no, on/off)");
    }
    return std::nullopt;
  } else {
    std::string_view t = trim(text);
    const std::string expected = std::is_floating_point_v<T> ? "expected a number such as 0.5 or 2e-3"
                                 : std::is_signed_v<T>       ? "expected an integer such as 100"
                                                             : "expected a non-negative integer such as 100";
    if (t.empty()) return "empty value, " + expected;
    // from_chars refuses a leading '+'; people write "+1e-3" for clarity, so accept one.
    if (t.front() == '+' && t.size() > 1 && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
    T v{};
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (res.ec == std::errc::result_out_of_range) return "does not fit in type " + type_name<T>();
    if (res.ec != std::errc{}) return expected;
    if (res.ptr != t.data() + t.size()) {
      const std::string_view rest =
          trim(std::string_view(res.ptr, static_cast<std::size_t>(t.data() + t.size() - res.ptr)));
      if (!unit.empty() && unit != "-" && rest == unit)
        return "write the number without its unit (" + std::string(unit) +
               " is implied): " + std::string(t.substr(0, static_cast<std::size_t>(res.ptr - t.data())));
      return expected;
    }
    out = v;
    return std::nullopt;
  }
}

/// One parameter of the schema, type-erased; the callbacks reach into the struct it was read from.
struct Entry {
  std::string key;          ///< full key, "group.name" for nested structs
  std::string type;         ///< type name for --help
  std::string unit;         ///< SI unit, "-" for dimensionless, "" for text and flags
  std::string description;  ///< help text
  std::string allowed;      ///< allowed values with unit ("(0, 10] m", "one of {a, b}"), or ""
  bool is_bool = false;     ///< a bare --key on the command line sets it to true
  std::function<std::optional<std::string>(std::string_view)> parse;  ///< parse + assign, or the reason
  std::function<bool()> allowed_now;                                  ///< current value lies in the allowed set
  std::function<std::string()> get;                                   ///< current value as text
};

/// The visitor handed to describe(): records each parameter into a flat list of entries.
class SchemaBuilder {
 public:
  /// Parameter with no range: every finite number, any string, or a flag.
  template <class T>
  void operator()(std::string_view name, T& value, std::string_view unit, std::string_view description) {
    static_assert(is_param_type<T>, "parameter type must be double, float, an integer, bool or std::string");
    Entry e = make_entry(name, value, unit, description);
    if constexpr (std::is_floating_point_v<T>) {
      e.allowed = "any finite value";
      e.allowed_now = [&value] { return std::isfinite(value); };
    } else if constexpr (std::is_same_v<T, bool>) {
      e.allowed = "true or false";
      e.is_bool = true;
    }
    add(std::move(e));
  }

  /// Numeric parameter with an allowed interval.
  template <class T>
  void operator()(std::string_view name, T& value, std::string_view unit, const Range& range,
                  std::string_view description) {
    static_assert(is_param_number<T>, "a Range applies to numeric parameters only (use one_of for strings)");
    Entry e = make_entry(name, value, unit, description);
    if (range.empty())
      throw std::logic_error("icedem::io schema: parameter " + e.key + " has an empty range " + range.to_string());
    e.allowed = range.to_string(unit);
    e.allowed_now = [&value, range] {
      if constexpr (std::is_integral_v<T>)
        return range.contains(value);
      else
        return range.contains(static_cast<double>(value));
    };
    add(std::move(e));
  }

  /// String parameter restricted to a list of spellings.
  void operator()(std::string_view name, std::string& value, std::string_view unit, OneOf allowed,
                  std::string_view description) {
    Entry e = make_entry(name, value, unit, description);
    if (allowed.values.empty())
      throw std::logic_error("icedem::io schema: parameter " + e.key + " has an empty one_of list");
    e.allowed = allowed.to_string();
    e.allowed_now = [&value, allowed = std::move(allowed)] { return allowed.contains(value); };
    add(std::move(e));
  }

  /// Nested parameter struct: its keys become "name.key". The struct has its own describe().
  template <class S>
  void group(std::string_view name, S& sub) {
    check_name(name, "group");
    const std::size_t saved = prefix_.size();
    prefix_ += std::string(name) + ".";
    sub.describe(*this);
    prefix_.resize(saved);
  }

  /// The entries recorded so far, in schema order.
  [[nodiscard]] std::vector<Entry>& entries() { return entries_; }

 private:
  template <class T>
  Entry make_entry(std::string_view name, T& value, std::string_view unit, std::string_view description) {
    check_name(name, "parameter");
    Entry e;
    e.key = prefix_ + std::string(name);
    e.type = type_name<T>();
    e.unit = std::string(unit);
    e.description = std::string(description);
    const std::string unit_copy(unit);
    e.parse = [&value, unit_copy](std::string_view text) -> std::optional<std::string> {
      // Parse into a temporary so a malformed value leaves the struct unchanged.
      T tmp = value;
      auto reason = parse_value(text, tmp, unit_copy);
      if (!reason) value = std::move(tmp);
      return reason;
    };
    e.allowed_now = [] { return true; };
    e.get = [&value] { return format_value(value); };
    return e;
  }

  void check_name(std::string_view name, const char* what) const {
    const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!ok)
      throw std::logic_error(std::string("icedem::io schema: ") + what + " name \"" + std::string(name) +
                             "\" must be non-empty letters, digits and '_'");
    // "config" and "help" are the parser's own options; a parameter of that name could never be set.
    if (prefix_.empty() && (name == "config" || name == "help"))
      throw std::logic_error(std::string("icedem::io schema: \"") + std::string(name) + "\" is reserved");
  }

  void add(Entry e) {
    for (const auto& other : entries_)
      if (other.key == e.key) throw std::logic_error("icedem::io schema: parameter " + e.key + " is declared twice");
    entries_.push_back(std::move(e));
  }

  std::vector<Entry> entries_;
  std::string prefix_;
};

}  // namespace detail

/// A parameter struct: has `template <class V> void describe(V&)` listing its fields.
template <class P>
concept Describable = requires(P& p, detail::SchemaBuilder& b) {
  p.describe(b);
};

namespace detail {

/// The flat schema of params; the entries refer to params and are valid while it lives.
template <Describable P>
std::vector<Entry> collect(P& params) {
  SchemaBuilder b;
  params.describe(b);
  return std::move(b.entries());
}

/// Edit distance (insertions, deletions, substitutions), for "did you mean".
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The known key closest to an unknown one. A key that matches the last part of a nested key
/// ("thickness" for "ice.thickness") scores almost as well as an exact match: the usual slip
/// is forgetting the group.
inline std::string closest_key(std::string_view unknown, const std::vector<Entry>& entries) {
  const std::string u = to_lower(unknown);
  std::string best;
  std::size_t best_score = std::numeric_limits<std::size_t>::max();
  for (const auto& e : entries) {
    const std::string k = to_lower(e.key);
    std::size_t score = edit_distance(u, k);
    const auto dot = k.rfind('.');
    if (dot != std::string::npos) score = std::min(score, edit_distance(u, std::string_view(k).substr(dot + 1)) + 1);
    if (score < best_score) {
      best_score = score;
      best = e.key;
    }
  }
  return best;
}

/// Text from the input (a key, a value, a config line) as a message shows it: control bytes (a
/// NUL, a carriage return, an escape) as \xNN, and cut after 200 bytes with the length in all, so
/// that a damaged or binary file can neither end the message early (what() is a C string) nor
/// send control codes or megabytes to the terminal.
inline std::string shown(std::string_view s) {
  constexpr std::size_t max_bytes = 200;
  std::string r;
  for (const char ch : s.substr(0, max_bytes)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", static_cast<unsigned>(c));
      r += b;
    } else {
      r += ch;
    }
  }
  if (s.size() > max_bytes) r += "... (" + std::to_string(s.size()) + " bytes)";
  return r;
}

inline std::string from_clause(std::string_view source) {
  return source.empty() ? std::string() : " (from " + std::string(source) + ")";
}

[[noreturn]] inline void throw_unknown(std::string_view key, std::string_view source,
                                       const std::vector<Entry>& entries) {
  std::string msg = "unknown parameter \"" + shown(key) + "\"" + from_clause(source);
  if (!entries.empty()) msg += "; did you mean \"" + closest_key(key, entries) + "\"?";
  msg += " Run with --help to list all parameters.";
  throw ParameterError(msg);
}

[[noreturn]] inline void throw_not_allowed(const Entry& e, std::string_view value, std::string_view source) {
  const bool is_enum = e.allowed.rfind("one of", 0) == 0;
  std::string msg = "parameter " + e.key + " = \"" + shown(value) + "\"" + from_clause(source);
  msg += is_enum ? " is not allowed: expected " + e.allowed : " is out of range: allowed " + e.allowed;
  throw ParameterError(msg);
}

/// Parses and assigns one value, then range-checks it, so an error names where the value came from.
inline void apply_value(const Entry& e, std::string_view value, std::string_view source) {
  if (auto reason = e.parse(value)) {
    std::string msg = "parameter " + e.key + " = \"" + shown(value) + "\"" + from_clause(source) + " is not a valid " +
                      e.type + ": " + *reason;
    if (!e.allowed.empty()) msg += "; allowed " + e.allowed;
    throw ParameterError(msg);
  }
  if (!e.allowed_now()) throw_not_allowed(e, value, source);
}

inline const Entry* find_entry(const std::vector<Entry>& entries, std::string_view key) {
  for (const auto& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

/// Value part of a config line (after '='): a "quoted string" with \" and \\ escapes, or the text up
/// to a '#' comment, trimmed. Returns nothing if a quote is left open or text follows it.
inline std::optional<std::string> config_value(std::string_view rest) {
  rest = trim(rest);
  if (rest.empty() || rest.front() != '"') return std::string(trim(rest.substr(0, rest.find('#'))));
  std::string out;
  std::size_t i = 1;
  for (; i < rest.size() && rest[i] != '"'; ++i) {
    // Only \" and \\ are escapes, so a Windows path like "C:\data" reads as written.
    if (rest[i] == '\\' && i + 1 < rest.size() && (rest[i + 1] == '"' || rest[i + 1] == '\\')) ++i;
    out += rest[i];
  }
  if (i >= rest.size()) return std::nullopt;
  const std::string_view after = trim(rest.substr(i + 1));
  if (!after.empty() && after.front() != '#') return std::nullopt;
  return out;
}

/// Reads one `key = value` file; a key set twice in one file is refused (one of the two is a mistake).
inline void apply_config_file(const std::string& path, std::string_view from, const std::vector<Entry>& entries,
                              std::vector<std::string>& sources) {
  // A directory or a device (/dev/zero, a pipe) opens as a stream too: it would read as an empty
  // file, or never end.
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw ParameterError("config file \"" + shown(path) + "\"" + from_clause(from) +
                         " is not a regular file (a directory, device or pipe); give a key = value file");
  std::ifstream in(path);
  if (!in) throw ParameterError("cannot open config file \"" + shown(path) + "\"" + from_clause(from));
  std::map<std::string, std::size_t> seen;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::string_view text = line;
    if (line_no == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM from editors
    text = trim(text);
    if (text.empty() || text.front() == '#') continue;
    const std::string where = shown(path) + ":" + std::to_string(line_no);
    const auto eq = text.find('=');
    if (eq == std::string_view::npos)
      throw ParameterError(where + ": expected \"key = value\", got \"" + shown(text) + "\"");
    const std::string key(trim(text.substr(0, eq)));
    if (key.empty()) throw ParameterError(where + ": missing key before '='");
    if (key == "config") throw ParameterError(where + ": a config file cannot include another (config = ...)");
    const auto value = config_value(text.substr(eq + 1));
    if (!value)
      throw ParameterError(where + ": unterminated quote or text after the closing quote in \"" + shown(text) + "\"");
    const Entry* e = find_entry(entries, key);
    if (e == nullptr) throw_unknown(key, where, entries);
    if (const auto it = seen.find(key); it != seen.end())
      throw ParameterError(where + ": parameter " + key + " is already set on line " + std::to_string(it->second));
    seen.emplace(key, line_no);
    apply_value(*e, *value, where);
    sources[static_cast<std::size_t>(e - entries.data())] = where;
  }
}

inline std::string unit_or_dash(const std::string& unit) { return unit.empty() ? "-" : unit; }

}  // namespace detail

/// Fills params from command-line arguments (argv without argv[0]). Order of precedence, lowest first:
/// the struct's defaults, `--config=FILE` / `--config FILE` (several are read in order; each a file of
/// `key = value` lines, `#` comments), then `key=value` or `--key=value` arguments (a later one wins;
/// a bare `--flag` sets a bool to true). Each value is checked where it is given (so a bad value in a
/// file is refused even if the command line overrides it), and every value, defaults included, is
/// validated before returning. If `--help` or `-h` is present, nothing is parsed and
/// ParseOutcome::help is returned. Throws ParameterError.
template <Describable P>
ParseOutcome parse_args(P& params, const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") return ParseOutcome::help;

  const auto entries = detail::collect(params);
  std::vector<std::string> sources(entries.size(), "default value");
  std::vector<bool> is_config(args.size(), false);
  const auto arg_name = [](std::size_t i) { return "command line argument " + std::to_string(i + 1); };

  // Config files first, wherever they sit on the line, so that every key=value argument overrides them.
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    std::string path;
    if (a == "--config") {
      if (i + 1 >= args.size()) throw ParameterError("--config needs a file name (" + arg_name(i) + ")");
      is_config[i] = is_config[i + 1] = true;
      path = args[i + 1];
      detail::apply_config_file(path, arg_name(i + 1), entries, sources);
      ++i;
    } else if (a.starts_with("--config=") || a.starts_with("config=")) {
      is_config[i] = true;
      path = std::string(a.substr(a.find('=') + 1));
      if (path.empty()) throw ParameterError("--config needs a file name (" + arg_name(i) + ")");
      detail::apply_config_file(path, arg_name(i), entries, sources);
    }
  }

  for (std::size_t i = 0; i < args.size(); ++i) {
    if (is_config[i]) continue;
    std::string_view a = args[i];
    const std::string where = arg_name(i);
    const bool dashed = a.starts_with("--");
    if (dashed)
      a.remove_prefix(2);
    else if (a.starts_with("-"))
      throw ParameterError("unrecognised option \"" + detail::shown(args[i]) + "\" (" + where +
                           "): write key=value or --key=value; run with --help to list all parameters");
    const auto eq = a.find('=');
    const std::string key(detail::trim(a.substr(0, eq)));
    const detail::Entry* e = detail::find_entry(entries, key);
    if (e == nullptr) detail::throw_unknown(key, where, entries);
    if (eq == std::string_view::npos) {
      if (!e->is_bool)
        throw ParameterError("parameter " + key + " needs a value (" + where + "): write " + key + "=VALUE");
      detail::apply_value(*e, "true", where);
    } else {
      detail::apply_value(*e, a.substr(eq + 1), where);
    }
    sources[static_cast<std::size_t>(e - entries.data())] = where;
  }

  // Values nobody set are checked too: a default outside its own range is a bug to report, not to run with.
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (!entries[i].allowed_now()) detail::throw_not_allowed(entries[i], entries[i].get(), sources[i]);
  return ParseOutcome::run;
}

/// Rechecks every value against its range (for parameters edited in code after parsing).
/// Throws ParameterError naming the first offending key, its value and the allowed range with unit.
template <Describable P>
void validate(const P& params) {
  P copy = params;  // describe() binds non-const references; reading through a copy keeps params const
  for (const auto& e : detail::collect(copy))
    if (!e.allowed_now()) detail::throw_not_allowed(e, e.get(), "");
}

/// Table of the schema: key, type, unit, value (the defaults, for a default-constructed struct),
/// allowed range and description, one parameter per line.
template <Describable P>
void print_schema(std::ostream& os, const P& params) {
  P copy = params;
  const auto entries = detail::collect(copy);
  std::vector<std::array<std::string, 6>> rows;
  rows.push_back({"parameter", "type", "unit", "default", "allowed", "description"});
  for (const auto& e : entries)
    rows.push_back(
        {e.key, e.type, detail::unit_or_dash(e.unit), e.get(), e.allowed.empty() ? "-" : e.allowed, e.description});
  std::array<std::size_t, 5> width{};
  for (const auto& r : rows)
    for (std::size_t c = 0; c < width.size(); ++c) width[c] = std::max(width[c], r[c].size());
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t c = 0; c < width.size(); ++c) {
      line += r[c];
      line.append(width[c] - r[c].size() + 2, ' ');
    }
    line += r[5];
    os << detail::trim(line) << '\n';
  }
}

/// Usage line followed by the schema table: what `--help` prints.
template <Describable P>
void print_help(std::ostream& os, const P& params, std::string_view program) {
  os << "usage: " << program << " [--config=FILE] [key=value ...]\n"
     << "  FILE holds `key = value` lines (# starts a comment); command-line values override it.\n"
     << "  All quantities in SI units.\n\n";
  print_schema(os, params);
}

/// Writes every current value as a config file (with unit, range and description as comments), so a
/// run can record exactly what it used; reading it back with --config reproduces params exactly.
template <Describable P>
void write_config(std::ostream& os, const P& params) {
  P copy = params;
  os << "# icedem parameters; read back with --config=FILE\n";
  for (const auto& e : detail::collect(copy)) {
    const std::string value = e.get();
    if (value.find_first_of("\r\n") != std::string::npos)
      throw ParameterError("parameter " + e.key + " holds a line break, which a config file cannot represent");
    os << "# " << e.description;
    if (!e.unit.empty() && e.unit != "-") os << " [" << e.unit << "]";
    if (!e.allowed.empty()) os << ", allowed " << e.allowed;
    os << '\n' << e.key << " = " << value << '\n';
  }
}

/// Parses argc/argv (see parse_args). On --help prints print_help to `help_out` and returns no
/// parameters (the program then ends, with status 0: help is not an error); on bad input throws
/// ParameterError before the scenario does any work. The library never ends the process.
template <Describable P>
std::optional<P> parse(int argc, char** argv, std::ostream& help_out = std::cout) {
  P params{};
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  if (parse_args(params, args) == ParseOutcome::help) {
    print_help(help_out, params, argc > 0 ? argv[0] : "program");
    help_out.flush();
    return std::nullopt;
  }
  return params;
}

}  // namespace icedem::io
