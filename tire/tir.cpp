#include "tractionlab/tire/tir.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

namespace tl::tire {

TirError::TirError(std::string file, int line, int column, const std::string& what, const std::string& expected)
    : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what +
                         " (expected " + expected + ")"),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

namespace {

// ---------------------------------------------------------------------------------------
// The key table
// ---------------------------------------------------------------------------------------

enum class Dim { One, Len, Frc, Mas, Tim, Prs, Ang, Spd, Stf, Dmp, Ine, Acc, Tor, Frq, PLn, FpA };

// Which versions a key belongs to (bits), for TirFile::defaulted.
constexpr unsigned kM5 = 1, kM61 = 2, kM62 = 4;
constexpr unsigned All = kM5 | kM61 | kM62, M5 = kM5, M6 = kM61 | kM62, M62 = kM62, Inf = 0;

// Dimension names usable unqualified inside the X-macro.
constexpr Dim One = Dim::One, Len = Dim::Len, Frc = Dim::Frc, Mas = Dim::Mas, Tim = Dim::Tim, Prs = Dim::Prs,
              Ang = Dim::Ang, Spd = Dim::Spd, Stf = Dim::Stf, Dmp = Dim::Dmp, Ine = Dim::Ine, Acc = Dim::Acc,
              Tor = Dim::Tor, Frq = Dim::Frq, PLn = Dim::PLn, FpA = Dim::FpA;

struct KeyDef {
  std::string_view name;
  double MfParams::*member;
  Dim dim;
  unsigned use;
};

constexpr KeyDef kKeys[] = {
#define TL_TIRE_TIR_DEF(name, dim, use, def) {#name, &MfParams::name, dim, use},
    TL_TIRE_TIR_KEYS(TL_TIRE_TIR_DEF)
#undef TL_TIRE_TIR_DEF
};
constexpr std::size_t kNumKeys = std::size(kKeys);

// Keys whose value is a string (or a free token): kept in TirFile::strings.
constexpr std::string_view kStringKeys[] = {"FILE_TYPE",   "FILE_VERSION",         "FILE_FORMAT",
                                            "TYRESIDE",    "PROPERTY_FILE_FORMAT", "FUNCTION_NAME",
                                            "TYRE_MODEL",  "COMMENT"};

// The sections of the TNO layout: table rows are not allowed in them.
constexpr std::string_view kKeySections[] = {"MDI_HEADER",
                                             "UNITS",
                                             "MODEL",
                                             "DIMENSION",
                                             "OPERATING_CONDITIONS",
                                             "INERTIA",
                                             "VERTICAL",
                                             "STRUCTURAL",
                                             "CONTACT_PATCH",
                                             "INFLATION_PRESSURE_RANGE",
                                             "VERTICAL_FORCE_RANGE",
                                             "LONG_SLIP_RANGE",
                                             "SLIP_ANGLE_RANGE",
                                             "INCLINATION_ANGLE_RANGE",
                                             "SCALING_COEFFICIENTS",
                                             "LONGITUDINAL_COEFFICIENTS",
                                             "OVERTURNING_COEFFICIENTS",
                                             "LATERAL_COEFFICIENTS",
                                             "ROLLING_COEFFICIENTS",
                                             "ALIGNING_COEFFICIENTS",
                                             "TURNSLIP_COEFFICIENTS"};

constexpr std::size_t kMaxFileBytes = 4u << 20;
constexpr std::size_t kMaxLineBytes = 4096;
constexpr std::size_t kMaxKeyBytes = 64;
constexpr std::size_t kMaxValueBytes = 256;
constexpr std::size_t kMaxEntries = 10000;

template <std::size_t N>
bool contains(const std::string_view (&list)[N], std::string_view s) {
  for (std::string_view x : list)
    if (x == s) return true;
  return false;
}

std::optional<std::size_t> key_index(std::string_view upper) {
  for (std::size_t i = 0; i < kNumKeys; ++i)
    if (kKeys[i].name == upper) return i;
  return std::nullopt;
}

char upper(char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c; }
char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
std::string to_upper(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = upper(c);
  return r;
}
std::string to_lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = lower(c);
  return r;
}
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_ident_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_ident(char c) { return is_ident_start(c) || is_digit(c); }
bool is_comment(char c) { return c == '$' || c == '!'; }

// A byte for a message: printable ASCII as itself, anything else as \xNN.
std::string show(std::string_view s) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string r;
  for (char ch : s.substr(0, 64)) {
    const auto u = static_cast<unsigned char>(ch);
    if (u >= 0x20 && u < 0x7f) {
      r += ch;
    } else {
      r += "\\x";
      r += hex[u >> 4];
      r += hex[u & 15];
    }
  }
  if (s.size() > 64) r += "...";
  return r;
}

// ---------------------------------------------------------------------------------------
// Numbers: [+-]? (digits [. digits*] | . digits) ([eEdD] [+-]? digits)?, nothing else.
// ---------------------------------------------------------------------------------------

constexpr const char* kNumberExpected = "a decimal number such as 1, -2.5, 1e-3 or 1.0D-3";

enum class NumStatus { Ok, Syntax, Range };

NumStatus parse_number(std::string_view tok, double& out) {
  std::string buf;
  buf.reserve(tok.size());
  std::size_t i = 0;
  const std::size_t n = tok.size();
  if (i < n && (tok[i] == '+' || tok[i] == '-')) {
    if (tok[i] == '-') buf += '-';
    ++i;
  }
  std::size_t int_digits = 0, frac_digits = 0;
  while (i < n && is_digit(tok[i])) {
    buf += tok[i++];
    ++int_digits;
  }
  if (i < n && tok[i] == '.') {
    buf += tok[i++];
    while (i < n && is_digit(tok[i])) {
      buf += tok[i++];
      ++frac_digits;
    }
  }
  if (int_digits + frac_digits == 0) return NumStatus::Syntax;
  if (i < n && (tok[i] == 'e' || tok[i] == 'E' || tok[i] == 'd' || tok[i] == 'D')) {
    buf += 'e';
    ++i;
    if (i < n && (tok[i] == '+' || tok[i] == '-')) buf += tok[i++];
    std::size_t exp_digits = 0;
    while (i < n && is_digit(tok[i])) {
      buf += tok[i++];
      ++exp_digits;
    }
    if (exp_digits == 0) return NumStatus::Syntax;
  }
  if (i != n) return NumStatus::Syntax;
  double v = 0.0;
  const char* first = buf.data();
  const char* last = buf.data() + buf.size();
  const auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) return NumStatus::Range;
  if (ec != std::errc() || ptr != last) return NumStatus::Syntax;
  if (!std::isfinite(v)) return NumStatus::Range;
  out = v;
  return NumStatus::Ok;
}

// ---------------------------------------------------------------------------------------
// Units
// ---------------------------------------------------------------------------------------

struct UnitName {
  std::string_view name;
  double si;
};
constexpr double kPi = 3.14159265358979323846;
constexpr UnitName kLengthUnits[] = {{"meter", 1.0},      {"meters", 1.0},      {"metre", 1.0},      {"m", 1.0},
                                     {"millimeter", 1e-3}, {"millimeters", 1e-3}, {"millimetre", 1e-3}, {"mm", 1e-3},
                                     {"centimeter", 1e-2}, {"cm", 1e-2},          {"kilometer", 1e3},   {"km", 1e3},
                                     {"inch", 0.0254},     {"in", 0.0254},        {"foot", 0.3048},     {"feet", 0.3048},
                                     {"ft", 0.3048},       {"mile", 1609.344}};
constexpr UnitName kForceUnits[] = {{"newton", 1.0},
                                    {"n", 1.0},
                                    {"kilonewton", 1e3},
                                    {"kilo_newton", 1e3},
                                    {"kn", 1e3},
                                    {"pound_force", 4.4482216152605},
                                    {"lbf", 4.4482216152605},
                                    {"kpound_force", 4448.2216152605},
                                    {"kip", 4448.2216152605},
                                    {"kilogram_force", 9.80665},
                                    {"kg_force", 9.80665},
                                    {"kgf", 9.80665},
                                    {"ounce_force", 0.27801385095378125},
                                    {"dyne", 1e-5}};
constexpr UnitName kAngleUnits[] = {{"radian", 1.0},         {"radians", 1.0},          {"rad", 1.0},
                                    {"degree", kPi / 180.0}, {"degrees", kPi / 180.0}, {"deg", kPi / 180.0}};
constexpr UnitName kMassUnits[] = {{"kg", 1.0},           {"kilogram", 1.0},           {"kilograms", 1.0},
                                   {"gram", 1e-3},        {"grams", 1e-3},             {"g", 1e-3},
                                   {"tonne", 1e3},        {"megagram", 1e3},           {"pound_mass", 0.45359237},
                                   {"lbm", 0.45359237},   {"kpound_mass", 453.59237}, {"slug", 14.593902937206364},
                                   {"ounce_mass", 0.028349523125}};
constexpr UnitName kTimeUnits[] = {{"second", 1.0},      {"seconds", 1.0}, {"sec", 1.0},   {"s", 1.0},
                                   {"millisecond", 1e-3}, {"ms", 1e-3},     {"minute", 60.0}, {"min", 60.0},
                                   {"hour", 3600.0},     {"hr", 3600.0}};
constexpr UnitName kPressureUnits[] = {{"pascal", 1.0},     {"pa", 1.0},    {"n/m^2", 1.0},     {"n/m2", 1.0},
                                       {"kilopascal", 1e3}, {"kpa", 1e3},   {"megapascal", 1e6}, {"mpa", 1e6},
                                       {"bar", 1e5},        {"mbar", 100.0}, {"millibar", 100.0}, {"psi", 6894.757293168361},
                                       {"atm", 101325.0}};

template <std::size_t N>
std::optional<double> unit_factor(const UnitName (&table)[N], std::string_view name) {
  const std::string l = to_lower(name);
  for (const UnitName& u : table)
    if (u.name == l) return u.si;
  return std::nullopt;
}

template <std::size_t N>
std::string unit_list(const UnitName (&table)[N]) {
  std::string r = "one of";
  double last = -1.0;
  bool first = true;
  for (const UnitName& u : table) {
    if (u.si == last) continue;  // one name per unit
    last = u.si;
    r += first ? " '" : ", '";
    r += u.name;
    r += "'";
    first = false;
  }
  return r;
}

// ---------------------------------------------------------------------------------------
// The scanner
// ---------------------------------------------------------------------------------------

struct Loc {
  int line = 0;
  int col = 0;
};

struct Value {
  std::string_view text;  // without quotes
  bool quoted = false;
  Loc loc;
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  TirFile run();

 private:
  [[noreturn]] void fail(Loc loc, const std::string& what, const std::string& expected) const {
    throw TirError(name_, loc.line, loc.col, what, expected);
  }
  Loc at(std::size_t col0) const { return {line_no_, static_cast<int>(col0) + 1}; }

  void line(std::string_view ln);
  void entry(std::string_view key, Loc key_loc, const Value& v);
  void unit(std::string_view key, const Value& v);
  double number(std::string_view key, const Value& v) const;
  void finish();

  std::string_view text_;
  const std::string& name_;
  TirFile out_;
  int line_no_ = 0;
  std::string section_;  // upper case; "" before any header
  Loc section_loc_{};
  bool key_section_ = false;
  std::size_t entries_ = 0;

  std::array<double, kNumKeys> raw_{};
  std::array<Loc, kNumKeys> loc_{};  // line 0: not given
  std::map<std::string, Loc, std::less<>> string_loc_;
  std::map<std::string, Loc, std::less<>> extra_loc_;
  std::map<std::string, Loc, std::less<>> section_locs_;
  Loc fittyp_loc_{};
  double fittyp_ = 0.0;
  std::array<Loc, 6> unit_loc_{};  // LENGTH FORCE ANGLE MASS TIME PRESSURE
};

TirFile Parser::run() {
  if (text_.size() > kMaxFileBytes) fail({1, 1}, "file too large (" + std::to_string(text_.size()) + " bytes)",
                                         "at most " + std::to_string(kMaxFileBytes) + " bytes");
  std::string_view rest = text_;
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    std::string_view ln = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++line_no_;
    if (line_no_ > 1'000'000) fail(at(0), "too many lines", "at most 1000000 lines");
    if (!ln.empty() && ln.back() == '\r') ln.remove_suffix(1);
    if (ln.size() > kMaxLineBytes)
      fail(at(kMaxLineBytes), "line too long (" + std::to_string(ln.size()) + " bytes)",
           "at most " + std::to_string(kMaxLineBytes) + " bytes a line");
    line(ln);
  }
  finish();
  return std::move(out_);
}

void Parser::line(std::string_view ln) {
  std::size_t i = 0;
  const std::size_t n = ln.size();
  const auto skip_space = [&] {
    while (i < n && is_space(ln[i])) ++i;
  };
  const auto expect_end = [&](const char* after) {
    skip_space();
    if (i < n && !is_comment(ln[i]))
      fail(at(i), std::string("unexpected '") + show(ln.substr(i, 1)) + "' after " + after,
           "the end of the line or a comment starting with $ or !");
  };
  skip_space();
  if (i == n || is_comment(ln[i])) return;

  if (ln[i] == '[') {  // section header
    ++i;
    skip_space();
    const std::size_t start = i;
    while (i < n && (is_ident(ln[i]) || ln[i] == ' ')) ++i;
    std::string_view nm = ln.substr(start, i - start);
    while (!nm.empty() && nm.back() == ' ') nm.remove_suffix(1);
    if (nm.empty()) fail(at(start), "empty or malformed section name", "a name such as [VERTICAL]");
    if (i == n || ln[i] != ']')
      fail(at(i), i == n ? "unterminated section header" : "unexpected '" + show(ln.substr(i, 1)) + "' in section name",
           "']' closing the section name");
    ++i;
    section_ = to_upper(nm);
    section_loc_ = at(start - 1);
    key_section_ = contains(kKeySections, section_);
    if (!section_locs_.count(section_)) section_locs_.emplace(section_, section_loc_);
    expect_end("the section header");
    return;
  }

  if (!is_ident_start(ln[i])) {
    // Table rows ({header} lines, rows of numbers) belong to the other sections.
    const char c = ln[i];
    const bool table = c == '{' || is_digit(c) || c == '-' || c == '+' || c == '.';
    if (table && !key_section_ && !section_.empty()) return;
    fail(at(i), "unexpected '" + show(ln.substr(i, 1)) + "'" + (table ? " (a table row) in [" + section_ + "]" : ""),
         "KEY = VALUE, a [SECTION] header or a comment");
  }
  const std::size_t kstart = i;
  while (i < n && is_ident(ln[i])) ++i;
  const std::string_view key = ln.substr(kstart, i - kstart);
  if (key.size() > kMaxKeyBytes)
    fail(at(kstart), "key too long (" + std::to_string(key.size()) + " bytes)",
         "a key of at most " + std::to_string(kMaxKeyBytes) + " bytes");
  skip_space();
  if (i == n || ln[i] != '=')
    fail(at(i), i == n ? "missing '=' after " + to_upper(key) : "unexpected '" + show(ln.substr(i, 1)) + "' after key " + to_upper(key),
         "KEY = VALUE");
  ++i;
  skip_space();
  if (i == n || is_comment(ln[i]))
    fail(at(i), "missing value for " + to_upper(key), "a number or a quoted string after '='");
  Value v;
  v.loc = at(i);
  if (ln[i] == '\'' || ln[i] == '"') {
    const char q = ln[i];
    const std::size_t close = ln.find(q, i + 1);
    if (close == std::string_view::npos)
      fail(at(i), "unterminated string for " + to_upper(key), std::string("a closing ") + q);
    v.text = ln.substr(i + 1, close - i - 1);
    v.quoted = true;
    i = close + 1;
  } else {
    const std::size_t vstart = i;
    while (i < n && !is_space(ln[i]) && !is_comment(ln[i])) {
      if (ln[i] == '\'' || ln[i] == '"')
        fail(at(i), "unexpected quote in the value of " + to_upper(key), "a number or a whole quoted string");
      ++i;
    }
    v.text = ln.substr(vstart, i - vstart);
  }
  if (v.text.size() > kMaxValueBytes)
    fail(v.loc, "value too long (" + std::to_string(v.text.size()) + " bytes)",
         "a value of at most " + std::to_string(kMaxValueBytes) + " bytes");
  for (std::size_t k = 0; k < v.text.size(); ++k) {
    const auto u = static_cast<unsigned char>(v.text[k]);
    if (u < 0x20 && v.text[k] != '\t')
      fail({v.loc.line, v.loc.col + static_cast<int>(k) + (v.quoted ? 1 : 0)},
           "control character " + show(v.text.substr(k, 1)) + " in the value of " + to_upper(key), "printable text");
  }
  expect_end(("the value of " + to_upper(key)).c_str());
  if (++entries_ > kMaxEntries)
    fail(at(kstart), "too many entries", "at most " + std::to_string(kMaxEntries) + " KEY = VALUE lines");
  entry(key, at(kstart), v);
}

double Parser::number(std::string_view key, const Value& v) const {
  if (v.quoted)
    fail(v.loc, "a string '" + show(v.text) + "' for " + std::string(key), kNumberExpected);
  double d = 0.0;
  switch (parse_number(v.text, d)) {
    case NumStatus::Ok:
      return d;
    case NumStatus::Range:
      fail(v.loc, "number " + show(v.text) + " out of range for " + std::string(key),
           "a finite number of magnitude below 1.8e308 and not below 2.2e-308 unless 0");
    case NumStatus::Syntax:
      break;
  }
  fail(v.loc, "bad number '" + show(v.text) + "' for " + std::string(key), kNumberExpected);
}

void Parser::entry(std::string_view raw_key, Loc key_loc, const Value& v) {
  const std::string key = to_upper(raw_key);

  // Units: every key of [UNITS]; in other sections (a flat layout), the unit names
  // with a string value (MASS = 17.4 is the tyre mass, MASS = 'kg' a unit).
  static constexpr std::string_view unit_keys[] = {"LENGTH", "FORCE", "ANGLE", "MASS", "TIME", "PRESSURE"};
  const bool unit_key = contains(unit_keys, key);
  if ((section_ == "UNITS" && unit_key) || (unit_key && key != "MASS") || (key == "MASS" && v.quoted)) {
    unit(key, v);
    return;
  }
  if (section_ == "UNITS") {  // another key in [UNITS] (e.g. TEMPERATURE): not ours
    if (!extra_loc_.count(key)) {
      extra_loc_.emplace(key, key_loc);
      out_.unknown.push_back(key);
    }
    return;
  }

  if (contains(kStringKeys, key)) {
    if (const auto it = string_loc_.find(key); it != string_loc_.end())
      fail(key_loc, "duplicate key " + key + " (first given at line " + std::to_string(it->second.line) + ")",
           "each key once");
    string_loc_.emplace(key, key_loc);
    out_.strings.emplace(key, std::string(v.text));
    return;
  }

  if (key == "FITTYP") {
    if (fittyp_loc_.line)
      fail(key_loc, "duplicate key FITTYP (first given at line " + std::to_string(fittyp_loc_.line) + ")",
           "each key once");
    const double d = number(key, v);
    if (d != std::floor(d) || std::abs(d) > 1e6)
      fail(v.loc, "FITTYP " + show(v.text) + " is not an integer", "FITTYP = 6, 21, 61 or 62");
    fittyp_ = d;
    fittyp_loc_ = key_loc;
    return;
  }

  if (const auto idx = key_index(key)) {
    if (loc_[*idx].line)
      fail(key_loc, "duplicate key " + key + " (first given at line " + std::to_string(loc_[*idx].line) + ")",
           "each key once");
    raw_[*idx] = number(key, v);
    loc_[*idx] = key_loc;
    return;
  }

  // Unknown key: kept by name (and its number, if it is one), otherwise ignored.
  if (const auto it = extra_loc_.find(key); it != extra_loc_.end())
    fail(key_loc, "duplicate key " + key + " (first given at line " + std::to_string(it->second.line) + ")",
         "each key once");
  extra_loc_.emplace(key, key_loc);
  out_.unknown.push_back(key);
  double d = 0.0;
  if (!v.quoted && parse_number(v.text, d) == NumStatus::Ok) out_.extra.emplace(key, d);
}

void Parser::unit(std::string_view key, const Value& v) {
  std::size_t slot = 0;
  std::optional<double> f;
  std::string expected;
  std::string* name = nullptr;
  double* si = nullptr;
  TirUnits& u = out_.units;
  if (key == "LENGTH") {
    slot = 0, f = unit_factor(kLengthUnits, v.text), expected = unit_list(kLengthUnits), name = &u.length, si = &u.length_si;
  } else if (key == "FORCE") {
    slot = 1, f = unit_factor(kForceUnits, v.text), expected = unit_list(kForceUnits), name = &u.force, si = &u.force_si;
  } else if (key == "ANGLE") {
    slot = 2, f = unit_factor(kAngleUnits, v.text), expected = unit_list(kAngleUnits), name = &u.angle, si = &u.angle_si;
  } else if (key == "MASS") {
    slot = 3, f = unit_factor(kMassUnits, v.text), expected = unit_list(kMassUnits), name = &u.mass, si = &u.mass_si;
  } else if (key == "TIME") {
    slot = 4, f = unit_factor(kTimeUnits, v.text), expected = unit_list(kTimeUnits), name = &u.time, si = &u.time_si;
  } else {
    slot = 5, f = unit_factor(kPressureUnits, v.text), expected = unit_list(kPressureUnits), name = &u.pressure,
    si = &u.pressure_si;
  }
  if (unit_loc_[slot].line)
    fail(v.loc, "duplicate unit " + std::string(key) + " (first given at line " + std::to_string(unit_loc_[slot].line) + ")",
         "each unit once");
  if (!f) fail(v.loc, "unknown " + std::string(key) + " unit '" + show(v.text) + "'", expected);
  unit_loc_[slot] = v.loc;
  *name = std::string(v.text);
  *si = *f;
}

void Parser::finish() {
  TirFile& f = out_;
  f.name = name_;
  const TirUnits& u = f.units;
  const Loc file_start{1, 1};
  const auto where = [&](std::string_view section) {
    const auto it = section_locs_.find(section);
    return it != section_locs_.end() ? it->second : file_start;
  };

  // Version.
  if (const auto it = f.strings.find("PROPERTY_FILE_FORMAT"); it != f.strings.end())
    f.property_file_format = to_upper(it->second);
  const bool pac2002 = f.property_file_format == "PAC2002";
  const int ft = static_cast<int>(fittyp_);
  if (!fittyp_loc_.line) {
    if (!pac2002) fail(where("MODEL"), "missing FITTYP", "FITTYP = 6, 21, 61 or 62 in [MODEL], or PROPERTY_FILE_FORMAT = 'PAC2002'");
    f.version = MfVersion::PAC2002;
  } else if (ft == 61 || ft == 62) {
    if (pac2002)
      fail(fittyp_loc_, "FITTYP " + std::to_string(ft) + " with PROPERTY_FILE_FORMAT 'PAC2002'",
           "FITTYP 6, 21 or none for a PAC2002 file");
    f.version = ft == 61 ? MfVersion::MF61 : MfVersion::MF62;
  } else if (ft == 6 || ft == 21) {
    f.version = pac2002 ? MfVersion::PAC2002 : MfVersion::MF52;
  } else {
    fail(fittyp_loc_, "FITTYP " + std::to_string(ft) + " is not supported", "FITTYP = 6 or 21 (MF 5.2), 61 (MF 6.1) or 62 (MF 6.2)");
  }
  f.fittyp = fittyp_loc_.line ? ft : 0;
  const unsigned vbit = (f.version == MfVersion::MF61) ? kM61 : (f.version == MfVersion::MF62) ? kM62 : kM5;

  // Values, converted to SI; defaults.
  const auto factor = [&](Dim d) {
    switch (d) {
      case Dim::One: return 1.0;
      case Dim::Len: return u.length_si;
      case Dim::Frc: return u.force_si;
      case Dim::Mas: return u.mass_si;
      case Dim::Tim: return u.time_si;
      case Dim::Prs: return u.pressure_si;
      case Dim::Ang: return u.angle_si;
      case Dim::Spd: return u.length_si / u.time_si;
      case Dim::Stf: return u.force_si / u.length_si;
      case Dim::Dmp: return u.force_si * u.time_si / u.length_si;
      case Dim::Ine: return u.mass_si * u.length_si * u.length_si;
      case Dim::Acc: return u.length_si / (u.time_si * u.time_si);
      case Dim::Tor: return u.force_si * u.length_si / u.angle_si;
      case Dim::Frq: return 1.0 / u.time_si;
      case Dim::PLn: return 1.0 / u.length_si;
      case Dim::FpA: return u.force_si / u.angle_si;
    }
    return 1.0;
  };
  f.present.assign(kNumKeys, 0);
  for (std::size_t i = 0; i < kNumKeys; ++i) {
    const KeyDef& k = kKeys[i];
    if (loc_[i].line) {
      const double v = raw_[i] * factor(k.dim);
      if (!std::isfinite(v))
        fail(loc_[i], std::string(k.name) + " out of range after conversion to SI", "a value that stays finite in SI units");
      f.p.*k.member = v;
      f.present[i] = 1;
    } else if (k.use & vbit) {
      f.defaulted.emplace_back(k.name);
    }
  }
  MfParams& p = f.p;
  const auto given = [&](double MfParams::*m) {
    for (std::size_t i = 0; i < kNumKeys; ++i)
      if (kKeys[i].member == m) return loc_[i];
    return Loc{};
  };
  if (vbit == kM5 && !given(&MfParams::PKY4).line) p.PKY4 = 2.0;  // the constant of the MF 5.2 K_ya
  if (!given(&MfParams::INFLPRES).line) p.INFLPRES = p.NOMPRES;

  // Required keys and sanity.
  if (!given(&MfParams::FNOMIN).line) fail(where("VERTICAL"), "missing FNOMIN", "FNOMIN = <nominal load> in [VERTICAL]");
  if (!given(&MfParams::UNLOADED_RADIUS).line)
    fail(where("DIMENSION"), "missing UNLOADED_RADIUS", "UNLOADED_RADIUS = <free radius> in [DIMENSION]");
  const auto positive = [&](double MfParams::*m, const char* nm) {
    if (!(p.*m > 0.0)) fail(given(m), std::string(nm) + " must be positive", std::string(nm) + " > 0");
  };
  positive(&MfParams::FNOMIN, "FNOMIN");
  positive(&MfParams::UNLOADED_RADIUS, "UNLOADED_RADIUS");
  if (given(&MfParams::LFZO).line) positive(&MfParams::LFZO, "LFZO");
  const auto nonneg = [&](double MfParams::*m, const char* nm) {
    if (p.*m < 0.0) fail(given(m), std::string(nm) + " must not be negative", std::string(nm) + " >= 0");
  };
  nonneg(&MfParams::LONGVL, "LONGVL");
  nonneg(&MfParams::VXLOW, "VXLOW");
  nonneg(&MfParams::NOMPRES, "NOMPRES");
  nonneg(&MfParams::INFLPRES, "INFLPRES");
  nonneg(&MfParams::FZMIN, "FZMIN");
  const auto range = [&](double MfParams::*lo, double MfParams::*hi, const char* lo_name, const char* hi_name) {
    if (p.*lo > p.*hi) {
      const Loc l = given(hi).line ? given(hi) : given(lo);
      fail(l, std::string(lo_name) + " > " + hi_name, std::string(lo_name) + " <= " + hi_name);
    }
  };
  range(&MfParams::FZMIN, &MfParams::FZMAX, "FZMIN", "FZMAX");
  range(&MfParams::KPUMIN, &MfParams::KPUMAX, "KPUMIN", "KPUMAX");
  range(&MfParams::ALPMIN, &MfParams::ALPMAX, "ALPMIN", "ALPMAX");
  range(&MfParams::CAMMIN, &MfParams::CAMMAX, "CAMMIN", "CAMMAX");
  range(&MfParams::PRESMIN, &MfParams::PRESMAX, "PRESMIN", "PRESMAX");
}

}  // namespace

double TirFile::coefficient(std::string_view key) const {
  const auto idx = key_index(to_upper(key));
  if (!idx) throw std::out_of_range("unknown .tir coefficient " + std::string(key));
  return p.*kKeys[*idx].member;
}

bool TirFile::is_known(std::string_view key) { return key_index(to_upper(key)).has_value(); }

bool TirFile::has(std::string_view key) const {
  const auto idx = key_index(to_upper(key));
  return idx && *idx < present.size() && present[*idx] != 0;
}

TirFile parse_tir(std::string_view text, const std::string& name) { return Parser(text, name).run(); }

TirFile read_tir(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TirError(path, 1, 1, "cannot open the file", "a readable .tir file");
  std::string text;
  std::array<char, 65536> buf{};
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    text.append(buf.data(), static_cast<std::size_t>(got));
    if (text.size() > kMaxFileBytes)
      throw TirError(path, 1, 1, "file too large (over " + std::to_string(kMaxFileBytes) + " bytes)",
                     "at most " + std::to_string(kMaxFileBytes) + " bytes");
  }
  if (in.bad()) throw TirError(path, 1, 1, "read error", "a readable .tir file");
  return parse_tir(text, path);
}

}  // namespace tl::tire
