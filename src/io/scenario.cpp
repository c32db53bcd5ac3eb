#include "mavoid/io/scenario.hpp"
#include "mavoid/io/input_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mavoid/io/world_json.hpp"
#include "mavoid/aircraft/wind.hpp"

namespace mavoid::io {

namespace fs = std::filesystem;
using geometry::deg_to_rad;

namespace {

// ------------------------------------------------------------------------------ reading YAML

// Thrown inside the parsers only, with the message after "<file>: ".
struct Failure {
  std::string what;
};
[[noreturn]] void fail(std::string what) { throw Failure{std::move(what)}; }

std::string child(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

const char* describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

// Quoted scalars and explicit !!str are text, never numbers or booleans.
bool is_text(const YAML::Node& n) { return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"; }

// An interval for range checks and its text, "(0, 60]".
struct Bounds {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  [[nodiscard]] bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  [[nodiscard]] std::string text() const {
    return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
  }
};
constexpr Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Bounds open_closed(double lo, double hi) { return {lo, hi, true, false}; }
constexpr Bounds open(double lo, double hi) { return {lo, hi, true, true}; }
constexpr double kMaxC = kMaxWorldCoordinate_m;

double to_number(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar() || is_text(n)) fail(fmt::format("{}: expected a number, got {}", path, n.IsScalar() ? "a quoted string" : describe(n)));
  const std::string& s = n.Scalar();
  std::string_view t(s);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t == ".inf" || t == ".Inf" || t == ".INF" || t == "-.inf" || t == "-.Inf" || t == "-.INF" || t == ".nan" ||
      t == ".NaN" || t == ".NAN")
    fail(fmt::format("{}: expected a finite number, got {}", path, s));
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || t.empty())
    fail(fmt::format("{}: expected a number, got '{}'", path, s));
  if (!std::isfinite(v)) fail(fmt::format("{}: expected a finite number, got {}", path, s));
  return v;
}

double to_number(const YAML::Node& n, const std::string& path, const Bounds& b) {
  const double v = to_number(n, path);
  if (!b.contains(v)) fail(fmt::format("{} = {} is out of range {}", path, v, b.text()));
  return v;
}

std::uint64_t to_whole(const YAML::Node& n, const std::string& path, std::uint64_t lo, std::uint64_t hi) {
  if (!n.IsScalar() || is_text(n)) fail(fmt::format("{}: expected a whole number, got {}", path, n.IsScalar() ? "a quoted string" : describe(n)));
  const std::string& s = n.Scalar();
  std::string_view t(s);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc() && end == t.data() + t.size() && !t.empty()) {
    if (v < lo || v > hi) fail(fmt::format("{} = {} is out of range [{}, {}]", path, v, lo, hi));
    return v;
  }
  // Written as a decimal (1e5, 3.0), negative or too large: whole numbers in range pass.
  double d = 0.0;
  const auto [dend, dec] = std::from_chars(t.data(), t.data() + t.size(), d);
  if (dec == std::errc() && dend == t.data() + t.size() && std::isfinite(d) && d == std::floor(d)) {
    if (d >= static_cast<double>(lo) && d <= static_cast<double>(hi) && d <= 9.0e15) return static_cast<std::uint64_t>(d);
    fail(fmt::format("{} = {} is out of range [{}, {}]", path, s, lo, hi));
  }
  fail(fmt::format("{}: expected a whole number, got '{}'", path, s));
}

bool to_bool(const YAML::Node& n, const std::string& path) {
  if (n.IsScalar() && !is_text(n)) {
    std::string s = n.Scalar();
    for (char& c : s) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
    fail(fmt::format("{}: expected true or false, got '{}'", path, n.Scalar()));
  }
  fail(fmt::format("{}: expected true or false, got {}", path, n.IsScalar() ? "a quoted string" : describe(n)));
}

std::string to_text(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(fmt::format("{}: expected a string, got {}", path, describe(n)));
  return n.Scalar();
}

// A list of exactly `count` numbers, e.g. [N, E, ALT].
std::vector<double> to_numbers(const YAML::Node& n, const std::string& path, std::size_t min_count, std::size_t max_count,
                               const char* form) {
  if (!n.IsSequence()) fail(fmt::format("{}: expected {}, got {}", path, form, describe(n)));
  if (n.size() < min_count || n.size() > max_count)
    fail(fmt::format("{}: expected {}, got a list of {}", path, form, n.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(to_number(n[i], fmt::format("{}[{}]", path, i)));
  return out;
}

// An [N, E, ALT] point in metres, returned in NED.
Vec3 to_point(const YAML::Node& n, const std::string& path) {
  const std::vector<double> v = to_numbers(n, path, 3, 3, "[N, E, ALT] (three numbers, metres)");
  for (std::size_t i = 0; i < 3; ++i)
    if (!(std::abs(v[i]) <= kMaxC)) fail(fmt::format("{}[{}] = {} is out of range {}", path, i, v[i], closed(-kMaxC, kMaxC).text()));
  return geometry::ned_from(v[0], v[1], v[2]);
}

// A mapping whose keys are checked against the allowed ones, each allowed once. A null node
// (a key with nothing after it) is an empty mapping.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, std::initializer_list<const char*> allowed)
      : node_(node), path_(std::move(path)), allowed_(allowed) {
    if (node.IsNull()) return;
    if (!node.IsMap())
      fail(fmt::format("{}expected a mapping, got {}", path_.empty() ? "" : path_ + ": ", describe(node)));
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) fail(fmt::format("{}keys must be names, got {}", path_.empty() ? "" : path_ + ": ", describe(it->first)));
      const std::string& key = it->first.Scalar();
      bool known = false;
      for (const char* a : allowed_) known = known || key == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed_) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(fmt::format("{}unknown key '{}' (expected one of: {})", path_.empty() ? "" : path_ + ": ", key, list));
      }
      if (!seen.insert(key).second) fail(fmt::format("{}: given twice", child(path_, key)));
      entries_.emplace_back(key, it->second);
    }
  }

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::string path(std::string_view key) const { return child(path_, key); }
  [[nodiscard]] bool has(std::string_view key) const { return find(key) != nullptr; }
  [[nodiscard]] const YAML::Node* find(std::string_view key) const {
    for (const auto& e : entries_)
      if (e.first == key) return &e.second;
    return nullptr;
  }

  // Each reader leaves *out as it was when the key is absent.
  void number(std::string_view key, double* out, const Bounds& b) const {
    if (const YAML::Node* n = find(key)) *out = to_number(*n, path(key), b);
  }
  // An angle given in degrees (key ends in _deg), stored in radians.
  void degrees(std::string_view key, double* out_rad, const Bounds& b_deg) const {
    if (const YAML::Node* n = find(key)) *out_rad = deg_to_rad(to_number(*n, path(key), b_deg));
  }
  template <class Int>
  void whole(std::string_view key, Int* out, std::uint64_t lo, std::uint64_t hi) const {
    if (const YAML::Node* n = find(key)) *out = static_cast<Int>(to_whole(*n, path(key), lo, hi));
  }
  void boolean(std::string_view key, bool* out) const {
    if (const YAML::Node* n = find(key)) *out = to_bool(*n, path(key));
  }
  void text(std::string_view key, std::string* out) const {
    if (const YAML::Node* n = find(key)) *out = to_text(*n, path(key));
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::vector<const char*> allowed_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

std::string resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || base_dir.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

// Prefixes a validator's message with the section it belongs to unless it names it already.
std::string under(const std::string& section, const std::string& why) {
  if (why.rfind(section + ".", 0) == 0) return why;
  return section + "." + why;
}

// Parses text into the document's root node, or fails with the syntax error's line.
struct SyntaxError {
  std::string message;
};
// How many YAML documents hold content: a "---" line starts one, a "..." line ends one (YAML 1.2
// §9.1). Counted from the lines, not with YAML::LoadAll, which in yaml-cpp 0.7 loops forever on
// some malformed input (found by fuzz_scenario).
std::size_t documents_with_content(const std::string& text) {
  std::size_t total = 0;
  bool current_has_content = false;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    auto marker = [&](const char* m) {
      return line.compare(0, 3, m) == 0 && (line.size() == 3 || line[3] == ' ' || line[3] == '\t');
    };
    auto is_content = [](const std::string& rest) {
      const std::size_t first = rest.find_first_not_of(" \t");
      return first != std::string::npos && rest[first] != '#';
    };
    if (marker("---")) {
      if (current_has_content) ++total;
      current_has_content = is_content(line.substr(3));
    } else if (marker("...")) {
      if (current_has_content) ++total;
      current_has_content = false;
    } else if (!line.empty() && line[0] != '%' && is_content(line)) {
      current_has_content = true;
    }
  }
  return total + (current_has_content ? 1 : 0);
}

YAML::Node load_yaml(const std::string& text, const std::string& file) {
  YAML::Node document;
  try {
    document = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    if (e.mark.is_null()) throw SyntaxError{fmt::format("{}: YAML syntax error: {}", file, e.msg)};
    throw SyntaxError{fmt::format("{}:{}: YAML syntax error: {} (column {})", file, e.mark.line + 1, e.msg, e.mark.column + 1)};
  }
  // Only the first document would be read; the others would be ignored without a word.
  if (const std::size_t n = documents_with_content(text); n > 1)
    throw SyntaxError{fmt::format("{}: holds {} YAML documents (separated by '---'); a file holds one", file, n)};
  return document;
}

bool read_text_file(const std::string& path, std::string* text, std::string* error) {
  return read_input_file(path, kMaxSmallFileBytes, text, error);
}

// ------------------------------------------------------------------------------ airframes

struct AirframeNumber {
  const char* key;
  double aircraft::Airframe::*field;
};

// Every number of aircraft::Airframe under its own name (the actuator limits apart).
constexpr AirframeNumber kAirframeNumbers[] = {
    {"mass_kg", &aircraft::Airframe::mass_kg},
    {"jx_kgm2", &aircraft::Airframe::jx_kgm2},
    {"jy_kgm2", &aircraft::Airframe::jy_kgm2},
    {"jz_kgm2", &aircraft::Airframe::jz_kgm2},
    {"jxz_kgm2", &aircraft::Airframe::jxz_kgm2},
    {"wing_area_m2", &aircraft::Airframe::wing_area_m2},
    {"wingspan_m", &aircraft::Airframe::wingspan_m},
    {"chord_m", &aircraft::Airframe::chord_m},
    {"air_density_kgm3", &aircraft::Airframe::air_density_kgm3},
    {"oswald_efficiency", &aircraft::Airframe::oswald_efficiency},
    {"c_l0", &aircraft::Airframe::c_l0},
    {"c_l_alpha", &aircraft::Airframe::c_l_alpha},
    {"c_l_q", &aircraft::Airframe::c_l_q},
    {"c_l_delta_e", &aircraft::Airframe::c_l_delta_e},
    {"c_d0", &aircraft::Airframe::c_d0},
    {"c_d_alpha", &aircraft::Airframe::c_d_alpha},
    {"c_d_q", &aircraft::Airframe::c_d_q},
    {"c_d_delta_e", &aircraft::Airframe::c_d_delta_e},
    {"c_d_p", &aircraft::Airframe::c_d_p},
    {"c_m0", &aircraft::Airframe::c_m0},
    {"c_m_alpha", &aircraft::Airframe::c_m_alpha},
    {"c_m_q", &aircraft::Airframe::c_m_q},
    {"c_m_delta_e", &aircraft::Airframe::c_m_delta_e},
    {"m_blend", &aircraft::Airframe::m_blend},
    {"alpha0_rad", &aircraft::Airframe::alpha0_rad},
    {"epsilon", &aircraft::Airframe::epsilon},
    {"c_y0", &aircraft::Airframe::c_y0},
    {"c_y_beta", &aircraft::Airframe::c_y_beta},
    {"c_y_p", &aircraft::Airframe::c_y_p},
    {"c_y_r", &aircraft::Airframe::c_y_r},
    {"c_y_delta_a", &aircraft::Airframe::c_y_delta_a},
    {"c_y_delta_r", &aircraft::Airframe::c_y_delta_r},
    {"c_ell0", &aircraft::Airframe::c_ell0},
    {"c_ell_beta", &aircraft::Airframe::c_ell_beta},
    {"c_ell_p", &aircraft::Airframe::c_ell_p},
    {"c_ell_r", &aircraft::Airframe::c_ell_r},
    {"c_ell_delta_a", &aircraft::Airframe::c_ell_delta_a},
    {"c_ell_delta_r", &aircraft::Airframe::c_ell_delta_r},
    {"c_n0", &aircraft::Airframe::c_n0},
    {"c_n_beta", &aircraft::Airframe::c_n_beta},
    {"c_n_p", &aircraft::Airframe::c_n_p},
    {"c_n_r", &aircraft::Airframe::c_n_r},
    {"c_n_delta_a", &aircraft::Airframe::c_n_delta_a},
    {"c_n_delta_r", &aircraft::Airframe::c_n_delta_r},
    {"min_airspeed_mps", &aircraft::Airframe::min_airspeed_mps},
    {"max_airspeed_mps", &aircraft::Airframe::max_airspeed_mps},
};
// Eq. 4.18's propulsion (propulsion: beard_mclain, the default).
constexpr AirframeNumber kBeardMcLainPropulsion[] = {
    {"prop_area_m2", &aircraft::Airframe::prop_area_m2},
    {"c_prop", &aircraft::Airframe::c_prop},
    {"k_motor", &aircraft::Airframe::k_motor},
    {"k_tp", &aircraft::Airframe::k_tp},
    {"k_omega", &aircraft::Airframe::k_omega},
};
constexpr AirframeNumber kAirframeLimitsDeg[] = {
    {"elevator_limit_deg", &aircraft::Airframe::elevator_limit_rad},
    {"aileron_limit_deg", &aircraft::Airframe::aileron_limit_rad},
    {"rudder_limit_deg", &aircraft::Airframe::rudder_limit_rad},
};

// propulsion: beard_mclain (eq. 4.18, the default; prop_area_m2, c_prop, k_motor, k_tp,
// k_omega) or propeller_polynomial (a propeller: mapping of diameter_m, c_t, c_p,
// motor_power_w in ascending powers, max_speed_rps). Each model's keys are refused with the
// other's, so that a number that would be ignored is not given.
void read_propulsion(const YAML::Node& root, aircraft::Airframe& a) {
  const std::string kind = root["propulsion"] ? to_text(root["propulsion"], "propulsion") : "beard_mclain";
  if (kind == "beard_mclain") {
    a.propulsion = aircraft::Propulsion::kBeardMcLain;
    if (root["propeller"]) fail("propeller: only with propulsion: propeller_polynomial (this airframe has beard_mclain)");
    for (const AirframeNumber& f : kBeardMcLainPropulsion) {
      if (!root[f.key]) fail(fmt::format("{}: missing (required with propulsion: beard_mclain)", f.key));
      a.*f.field = to_number(root[f.key], f.key);
    }
    return;
  }
  if (kind != "propeller_polynomial")
    fail(fmt::format("propulsion: expected beard_mclain or propeller_polynomial, got '{}'", kind));
  a.propulsion = aircraft::Propulsion::kPropellerPolynomial;
  for (const AirframeNumber& f : kBeardMcLainPropulsion) {
    if (root[f.key]) fail(fmt::format("{}: only with propulsion: beard_mclain (this airframe has propeller_polynomial)", f.key));
  }
  if (!root["propeller"]) fail("propeller: missing (required with propulsion: propeller_polynomial)");
  const Section s(root["propeller"], "propeller", {"diameter_m", "c_t", "c_p", "motor_power_w", "max_speed_rps"});
  aircraft::PropellerPolynomial& p = a.propeller;
  auto required = [&](const char* key) -> const YAML::Node& {
    const YAML::Node* n = s.find(key);
    if (n == nullptr) fail(fmt::format("{}: missing (required)", s.path(key)));
    return *n;
  };
  p.diameter_m = to_number(required("diameter_m"), s.path("diameter_m"), open_closed(0.0, 10.0));
  p.max_speed_rps = to_number(required("max_speed_rps"), s.path("max_speed_rps"), open_closed(0.0, 1e4));
  const std::pair<const char*, aircraft::PropellerPolynomial::Coefficients*> lists[] = {
      {"c_t", &p.c_t}, {"c_p", &p.c_p}, {"motor_power_w", &p.motor_power_w}};
  constexpr std::size_t kMax = aircraft::PropellerPolynomial::kMaxCoefficients;
  for (const auto& [key, out] : lists) {
    const std::vector<double> v = to_numbers(required(key), s.path(key), 1, kMax,
                                             "a list of 1 to 7 coefficients in ascending powers");
    out->fill(0.0);
    for (std::size_t i = 0; i < v.size(); ++i) (*out)[i] = v[i];
  }
}

aircraft::Airframe read_airframe(const YAML::Node& root, const std::string& default_name) {
  if (root.IsNull()) fail("the file is empty (expected a mapping of airframe parameters)");
  // The allowed keys: name, source, has_rudder, and the tables above.
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k{"name", "source", "propulsion", "propeller"};
    for (const AirframeNumber& f : kAirframeNumbers) k.emplace_back(f.key);
    for (const AirframeNumber& f : kBeardMcLainPropulsion) k.emplace_back(f.key);
    for (const AirframeNumber& f : kAirframeLimitsDeg) k.emplace_back(f.key);
    k.emplace_back("has_rudder");
    return k;
  }();
  if (!root.IsMap()) fail(fmt::format("expected a mapping of airframe parameters, got {}", describe(root)));
  std::set<std::string> seen;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    bool known = false;
    for (const std::string& k : keys) known = known || k == key;
    if (!known) {
      std::string list;
      for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
      fail(fmt::format("unknown key '{}' (expected one of: {})", key, list));
    }
    if (!seen.insert(key).second) fail(fmt::format("{}: given twice", key));
  }
  auto required = [&](const char* key) -> YAML::Node {
    const YAML::Node n = root[key];
    if (!n.IsDefined()) fail(fmt::format("{}: missing (required)", key));
    return n;
  };
  aircraft::Airframe a;
  a.name = root["name"] ? to_text(root["name"], "name") : default_name;
  a.source = root["source"] ? to_text(root["source"], "source") : std::string();
  for (const AirframeNumber& f : kAirframeNumbers) a.*f.field = to_number(required(f.key), f.key);
  read_propulsion(root, a);
  for (const AirframeNumber& f : kAirframeLimitsDeg) a.*f.field = deg_to_rad(to_number(required(f.key), f.key, closed(0.0, 90.0)));
  a.has_rudder = to_bool(required("has_rudder"), "has_rudder");
  if (std::string why = validate(a); !why.empty()) fail(why);
  return a;
}

// ------------------------------------------------------------------------------ scenarios

void read_city(const YAML::Node& node, world::CityParams& c) {
  const Section s(node, "world.city",
                  {"street_width_m", "building_width_m", "mean_height_m", "height_sd_m", "blocks_per_side", "built_fraction",
                   "min_height_m", "seed", "headroom_m"});
  s.number("street_width_m", &c.street_width_m, open_closed(0.0, 1000.0));
  s.number("building_width_m", &c.building_width_m, open_closed(0.0, 1000.0));
  s.number("mean_height_m", &c.mean_height_m, open_closed(0.0, 1000.0));
  s.number("height_sd_m", &c.height_sd_m, closed(0.0, 1000.0));
  s.whole("blocks_per_side", &c.blocks_per_side, 1, 1000);
  s.number("built_fraction", &c.built_fraction, closed(0.0, 1.0));
  s.number("min_height_m", &c.min_height_m, open_closed(0.0, 1000.0));
  s.whole("seed", &c.seed, 0, std::numeric_limits<std::uint64_t>::max());
  s.number("headroom_m", &c.headroom_m, open_closed(0.0, 10000.0));
  if (std::string why = world::validate(c); !why.empty()) fail(under("world.city", why));
}

void read_world(const Section& top, const std::string& base_dir, Scenario& sc) {
  const YAML::Node* node = top.find("world");
  const char* sources = "world.file, world.city, world.dem (with optional world.buildings) or world.buildings";
  if (node == nullptr || node->IsNull()) fail(fmt::format("world: missing (required): give one of {}", sources));
  const Section s(*node, "world",
                  {"file", "city", "dem", "buildings", "origin", "dem_spacing_m", "default_building_height_m"});
  std::vector<std::string> given;
  if (s.has("file")) given.emplace_back("world.file");
  if (s.has("city")) given.emplace_back("world.city");
  if (s.has("dem") || s.has("buildings")) given.emplace_back(s.has("dem") ? "world.dem" : "world.buildings");
  if (given.empty()) fail(fmt::format("world: no world source: give one of {}", sources));
  if (given.size() > 1)
    fail(fmt::format("world: {} and {} are both given; exactly one world source is allowed ({})", given[0], given[1], sources));

  if (const YAML::Node* f = s.find("file")) {
    sc.world_kind = Scenario::WorldKind::kFile;
    sc.world_file = resolve(base_dir, to_text(*f, "world.file"));
    if (sc.world_file.empty()) fail("world.file: expected a path, got an empty string");
  } else if (const YAML::Node* c = s.find("city")) {
    sc.world_kind = Scenario::WorldKind::kCity;
    world::CityParams city;
    read_city(*c, city);
    sc.city = city;
  } else {
    sc.world_kind = Scenario::WorldKind::kImport;
    if (const YAML::Node* d = s.find("dem")) {
      if (d->IsScalar()) {
        sc.dem_paths.push_back(resolve(base_dir, to_text(*d, "world.dem")));
      } else if (d->IsSequence() && d->size() > 0) {
        for (std::size_t i = 0; i < d->size(); ++i)
          sc.dem_paths.push_back(resolve(base_dir, to_text((*d)[i], fmt::format("world.dem[{}]", i))));
      } else {
        fail(fmt::format("world.dem: expected a list of raster paths, got {}", d->IsSequence() ? "an empty list" : describe(*d)));
      }
      for (std::size_t i = 0; i < sc.dem_paths.size(); ++i)
        if (sc.dem_paths[i].empty()) fail(fmt::format("world.dem[{}]: expected a path, got an empty string", i));
    }
    if (const YAML::Node* b = s.find("buildings")) {
      sc.buildings_file = resolve(base_dir, to_text(*b, "world.buildings"));
      if (sc.buildings_file.empty()) fail("world.buildings: expected a path, got an empty string");
    }
  }
  if (const YAML::Node* o = s.find("origin")) {
    const std::vector<double> v = to_numbers(*o, "world.origin", 2, 3, "[lat_deg, lon_deg] or [lat_deg, lon_deg, alt_m]");
    if (!closed(-90.0, 90.0).contains(v[0])) fail(fmt::format("world.origin[0] (latitude) = {} is out of range [-90, 90]", v[0]));
    if (!closed(-180.0, 180.0).contains(v[1]))
      fail(fmt::format("world.origin[1] (longitude) = {} is out of range [-180, 180]", v[1]));
    if (v.size() > 2 && !closed(-1e5, 1e5).contains(v[2]))
      fail(fmt::format("world.origin[2] (altitude) = {} is out of range [-100000, 100000]", v[2]));
    sc.origin = world::GeoOrigin{v[0], v[1], v.size() > 2 ? v[2] : 0.0};
  }
  if (s.has("dem_spacing_m") && sc.dem_paths.empty()) fail("world.dem_spacing_m: only meaningful with world.dem");
  s.number("dem_spacing_m", &sc.dem_spacing_m, closed(0.0, 10000.0));
  if (s.has("default_building_height_m") && sc.buildings_file.empty())
    fail("world.default_building_height_m: only meaningful with world.buildings");
  s.number("default_building_height_m", &sc.default_building_height_m, open_closed(0.0, 1000.0));
}

planning::AltitudeMode read_mode(const YAML::Node& n, const std::string& path) {
  const std::string m = to_text(n, path);
  if (const std::optional<planning::AltitudeMode> mode = planning::altitude_mode_from_name(m)) return *mode;
  fail(fmt::format("{} = '{}' is not one of: {}", path, m, planning::altitude_mode_names()));
}

void read_mission(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("mission");
  const char* forms = "mission.waypoints, or mission.start and mission.goal";
  if (node == nullptr || node->IsNull()) fail(fmt::format("mission: missing (required): give {}", forms));
  const Section s(*node, "mission",
                  {"waypoints", "start", "goal", "mode", "altitude_m", "height_agl_m", "turn_radius_m", "kappa", "clearance_m",
                   "max_turn_deg", "max_climb_deg", "max_descent_deg", "start_heading_deg"});
  planning::FlightConstraints& f = sc.flight;
  if (const YAML::Node* m = s.find("mode")) f.mode = read_mode(*m, "mission.mode");
  s.number("altitude_m", &f.altitude_m, closed(-1000.0, 20000.0));
  s.number("height_agl_m", &f.height_agl_m, closed(0.0, 10000.0));
  s.number("turn_radius_m", &f.turn_radius_m, open_closed(0.0, 10000.0));
  s.number("kappa", &f.kappa, closed(0.0, 1.0));
  s.number("clearance_m", &f.clearance_m, closed(0.0, 1000.0));
  // The planner takes turns below 0.95 pi only (planning::validate(FlightConstraints)).
  s.degrees("max_turn_deg", &f.max_turn_rad, open(0.0, 171.0));
  s.degrees("max_climb_deg", &f.max_climb_rad, closed(0.0, 60.0));
  s.degrees("max_descent_deg", &f.max_descent_rad, closed(0.0, 60.0));
  s.degrees("start_heading_deg", &f.start_heading_rad, closed(-360.0, 360.0));

  const bool has_wp = s.has("waypoints");
  const bool has_start = s.has("start");
  const bool has_goal = s.has("goal");
  if (has_wp && (has_start || has_goal))
    fail(fmt::format("mission: mission.waypoints and mission.{} are both given; give {}", has_start ? "start" : "goal", forms));
  if (has_wp) {
    const YAML::Node& w = *s.find("waypoints");
    if (!w.IsSequence()) fail(fmt::format("mission.waypoints: expected a list of [N, E, ALT], got {}", describe(w)));
    if (w.size() < 2) fail(fmt::format("mission.waypoints: {} waypoint{} given, at least 2 are needed", w.size(), w.size() == 1 ? "" : "s"));
    for (std::size_t i = 0; i < w.size(); ++i) {
      const Vec3 p = to_point(w[i], fmt::format("mission.waypoints[{}]", i));
      if (!sc.waypoints.empty() && (geometry::horizontal(p) - geometry::horizontal(sc.waypoints.back())).norm() < 1e-6)
        fail(fmt::format("mission.waypoints[{}]: at the horizontal position of mission.waypoints[{}]; a leg needs length", i, i - 1));
      sc.waypoints.push_back(p);
    }
  } else if (has_start || has_goal) {
    if (!has_goal) fail("mission.goal: missing (required with mission.start)");
    if (!has_start) fail("mission.start: missing (required with mission.goal)");
    sc.start = to_point(*s.find("start"), "mission.start");
    sc.goal = to_point(*s.find("goal"), "mission.goal");
  } else {
    fail(fmt::format("mission: no route: give {}", forms));
  }
  if (std::string why = planning::validate(f); !why.empty()) fail(under("mission", why));
}

void read_planner(const Section& top, Scenario& sc, bool* seed_given) {
  *seed_given = false;
  const YAML::Node* node = top.find("planner");
  if (node == nullptr) return;
  const Section s(*node, "planner", {"step_m", "goal_bias", "max_iterations", "time_limit_s", "anytime", "smooth", "seed"});
  planning::PlannerParams& p = sc.planner;
  s.number("step_m", &p.step_m, closed(0.0, 100000.0));
  s.number("goal_bias", &p.goal_bias, closed(0.0, 1.0));
  s.whole("max_iterations", &p.max_iterations, 1, 1000000000);
  s.number("time_limit_s", &sc.planner_time_limit_s, open_closed(0.0, 1e6));
  s.boolean("anytime", &p.anytime);
  s.boolean("smooth", &p.smooth);
  if (s.has("seed")) {
    s.whole("seed", &sc.planner_seed, 0, std::numeric_limits<std::uint64_t>::max());
    *seed_given = true;
  }
}

void read_guidance(const YAML::Node& node, aircraft::GuidanceParams& g) {
  const Section s(node, "aircraft.guidance",
                  {"alpha_airspeed_per_s", "alpha_roll_per_s", "altitude_b_h", "altitude_b_hdot", "roll_limit_deg",
                   "max_climb_rate_mps", "max_descent_rate_mps", "min_airspeed_mps", "max_airspeed_mps"});
  s.number("alpha_airspeed_per_s", &g.alpha_airspeed_per_s, open_closed(0.0, 100.0));
  s.number("alpha_roll_per_s", &g.alpha_roll_per_s, open_closed(0.0, 100.0));
  s.number("altitude_b_h", &g.altitude_b_h, open_closed(0.0, 100.0));
  s.number("altitude_b_hdot", &g.altitude_b_hdot, open_closed(0.0, 100.0));
  s.degrees("roll_limit_deg", &g.roll_limit_rad, open_closed(0.0, 80.0));
  s.number("max_climb_rate_mps", &g.max_climb_rate_mps, open_closed(0.0, 50.0));
  s.number("max_descent_rate_mps", &g.max_descent_rate_mps, open_closed(0.0, 50.0));
  s.number("min_airspeed_mps", &g.min_airspeed_mps, open_closed(0.0, 100.0));
  s.number("max_airspeed_mps", &g.max_airspeed_mps, open_closed(0.0, 200.0));
  if (!(g.max_airspeed_mps > g.min_airspeed_mps))
    fail(fmt::format("aircraft.guidance.max_airspeed_mps = {} must be above aircraft.guidance.min_airspeed_mps = {}", g.max_airspeed_mps,
                     g.min_airspeed_mps));
}

void read_aircraft(const Section& top, const std::string& base_dir, Scenario& sc) {
  flight::AutopilotParams& ap = sc.sim.autopilot;
  if (const YAML::Node* node = top.find("aircraft")) {
    const Section s(*node, "aircraft", {"model", "airframe", "airspeed_mps", "guidance"});
    if (const YAML::Node* m = s.find("model")) {
      const std::string model = to_text(*m, "aircraft.model");
      if (model == "6dof") sc.sim.model = aircraft::ModelKind::kSixDof;
      else if (model == "guidance") sc.sim.model = aircraft::ModelKind::kGuidance;
      else fail(fmt::format("aircraft.model = '{}' is not one of: 6dof, guidance", model));
    }
    if (const YAML::Node* a = s.find("airframe")) {
      const std::string name = to_text(*a, "aircraft.airframe");
      if (name.empty())
        fail(fmt::format("aircraft.airframe: expected one of {} or the path of an airframe file, got an empty string",
                         aircraft::builtin_airframe_names()));
      // A file's path is taken from the scenario's folder; a built-in name as it is.
      sc.airframe = aircraft::builtin_airframe(name) ? name : resolve(base_dir, name);
      AirframeLoad loaded = builtin_or_file_airframe(sc.airframe);
      if (!loaded.ok()) fail("aircraft.airframe: " + loaded.error);
      sc.sim.airframe = std::move(*loaded.airframe);
    }
    s.number("airspeed_mps", &ap.airspeed_mps, open_closed(0.0, 60.0));
    if (const YAML::Node* g = s.find("guidance")) read_guidance(*g, sc.sim.guidance);
  }
  // The commanded airspeed must lie in the envelope of the model that flies it.
  const bool six_dof = sc.sim.model == aircraft::ModelKind::kSixDof;
  const double lo = six_dof ? sc.sim.airframe.min_airspeed_mps : sc.sim.guidance.min_airspeed_mps;
  const double hi = six_dof ? sc.sim.airframe.max_airspeed_mps : sc.sim.guidance.max_airspeed_mps;
  if (!(ap.airspeed_mps >= lo && ap.airspeed_mps <= hi)) {
    fail(fmt::format("aircraft.airspeed_mps = {} is out of range [{}, {}] ({})", ap.airspeed_mps, lo, hi,
                     six_dof ? fmt::format("the envelope of airframe '{}'", sc.sim.airframe.name)
                             : std::string("aircraft.guidance.min_airspeed_mps to max_airspeed_mps")));
  }
}

void read_autopilot(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("autopilot");
  if (node == nullptr) return;
  flight::AutopilotParams& a = sc.sim.autopilot;
  const Section s(*node, "autopilot",
                  {"roll_limit_deg", "pitch_limit_deg", "roll_error_max_deg", "roll_damping", "course_bandwidth_separation",
                   "course_damping", "pitch_error_max_deg", "pitch_damping", "altitude_bandwidth_separation", "altitude_damping",
                   "course_max_natural_freq_radps", "altitude_max_natural_freq_radps", "airspeed_natural_freq_radps", "airspeed_damping",
                   "dutch_roll_damping_min", "yaw_damper_washout_s", "stall_margin_deg", "climb_rate_feedback", "turn_bank_reserve_deg", "follower"});
  s.degrees("roll_limit_deg", &a.roll_limit_rad, open_closed(0.0, 80.0));
  s.degrees("pitch_limit_deg", &a.pitch_limit_rad, open_closed(0.0, 45.0));
  s.degrees("roll_error_max_deg", &a.roll_error_max_rad, open_closed(0.0, 90.0));
  s.number("roll_damping", &a.roll_damping, open_closed(0.0, 10.0));
  s.number("course_bandwidth_separation", &a.course_bandwidth_separation, open_closed(0.0, 100.0));
  s.number("course_damping", &a.course_damping, open_closed(0.0, 10.0));
  s.degrees("pitch_error_max_deg", &a.pitch_error_max_rad, open_closed(0.0, 90.0));
  s.number("pitch_damping", &a.pitch_damping, open_closed(0.0, 10.0));
  s.number("altitude_bandwidth_separation", &a.altitude_bandwidth_separation, open_closed(0.0, 100.0));
  s.number("altitude_damping", &a.altitude_damping, open_closed(0.0, 10.0));
  s.number("course_max_natural_freq_radps", &a.course_max_natural_freq_radps, open_closed(0.0, 50.0));
  s.number("altitude_max_natural_freq_radps", &a.altitude_max_natural_freq_radps, open_closed(0.0, 50.0));
  s.number("airspeed_natural_freq_radps", &a.airspeed_natural_freq_radps, open_closed(0.0, 100.0));
  s.number("dutch_roll_damping_min", &a.dutch_roll_damping_min, closed(0.0, 2.0));
  s.number("yaw_damper_washout_s", &a.yaw_damper_washout_s, open_closed(0.0, 100.0));
  s.degrees("stall_margin_deg", &a.stall_margin_rad, closed(0.0, 10.0));
  s.number("climb_rate_feedback", &a.climb_rate_feedback, closed(0.0, 10.0));
  s.degrees("turn_bank_reserve_deg", &a.turn_bank_reserve_rad, closed(0.0, 30.0));
  s.number("airspeed_damping", &a.airspeed_damping, open_closed(0.0, 10.0));
  if (const YAML::Node* f = s.find("follower")) {
    const Section fs_(*f, "autopilot.follower", {"course_inf_deg", "k_line_per_m", "k_orbit"});
    fs_.degrees("course_inf_deg", &a.follower.course_inf_rad, open(0.0, 90.0));
    fs_.number("k_line_per_m", &a.follower.k_line_per_m, open_closed(0.0, 10.0));
    fs_.number("k_orbit", &a.follower.k_orbit, open_closed(0.0, 100.0));
  }
}

// The altitude above ground that selects the row of Table 4.1 (low below 300 m).
double nominal_height_m(const Scenario& sc) {
  const planning::FlightConstraints& f = sc.flight;
  if (f.mode == planning::AltitudeMode::kConstantHeight && f.height_agl_m > 0.0) return f.height_agl_m;
  if (f.mode == planning::AltitudeMode::kConstantAltitude && f.altitude_m != 0.0) return f.altitude_m;
  double h = 0.0;
  for (const Vec3& p : sc.waypoints) h = std::max(h, geometry::altitude_of(p));
  if (sc.start) h = std::max(h, geometry::altitude_of(*sc.start));
  if (sc.goal) h = std::max(h, geometry::altitude_of(*sc.goal));
  return h;
}

void read_wind(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("wind");
  if (node == nullptr) return;
  aircraft::WindParams& w = sc.sim.wind;
  const Section s(*node, "wind", {"steady_ned_mps", "gusts"});
  if (const YAML::Node* st = s.find("steady_ned_mps")) {
    const std::vector<double> v = to_numbers(*st, "wind.steady_ned_mps", 3, 3, "[N, E, D] (three numbers, m/s)");
    w.steady_ned_mps = Vec3(v[0], v[1], v[2]);
    const double speed = w.steady_ned_mps.norm();
    if (!(speed <= 30.0)) fail(fmt::format("wind.steady_ned_mps magnitude = {} is out of range [0, 30]", speed));
  }
  if (const YAML::Node* g = s.find("gusts")) {
    if (g->IsScalar()) {
      const std::string name = g->Scalar();
      if (name == "off" || name == "false" || name == "no") {
        w.gusts = aircraft::GustParams{};
        sc.gusts = "off";
      } else if (name == "light" || name == "moderate") {
        bool ok = false;
        w.gusts = aircraft::dryden_preset(name, nominal_height_m(sc), &ok);
        if (!ok) fail(fmt::format("wind.gusts = '{}': no Dryden preset for a flight at {} m", name, nominal_height_m(sc)));
        sc.gusts = name;
      } else {
        fail(fmt::format("wind.gusts = '{}' is not one of: off, light, moderate, or a mapping of sigma_u_mps, sigma_v_mps, "
                         "sigma_w_mps, length_u_m, length_v_m, length_w_m",
                         name));
      }
    } else {
      const Section gs(*g, "wind.gusts", {"sigma_u_mps", "sigma_v_mps", "sigma_w_mps", "length_u_m", "length_v_m", "length_w_m"});
      aircraft::GustParams& p = w.gusts;
      p = aircraft::GustParams{};
      p.enabled = true;
      gs.number("sigma_u_mps", &p.sigma_u_mps, closed(0.0, 10.0));
      gs.number("sigma_v_mps", &p.sigma_v_mps, closed(0.0, 10.0));
      gs.number("sigma_w_mps", &p.sigma_w_mps, closed(0.0, 10.0));
      gs.number("length_u_m", &p.length_u_m, open_closed(0.0, 2000.0));
      gs.number("length_v_m", &p.length_v_m, open_closed(0.0, 2000.0));
      gs.number("length_w_m", &p.length_w_m, open_closed(0.0, 2000.0));
      sc.gusts = "custom";
    }
  }
}

void read_sensors(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("sensors");
  if (node == nullptr) return;
  aircraft::SensorParams& p = sc.sim.sensors;
  const Section s(*node, "sensors",
                  {"gps_rate_hz", "gps_sigma_ne_m", "gps_sigma_d_m", "gps_time_constant_s", "gps_velocity_sigma_mps",
                   "gyro_sigma_deg_s", "attitude_sigma_deg", "pitot_sigma_pa", "baro_sigma_pa", "air_density_kgm3",
                   "rangefinder_sigma_m", "rangefinder_max_m", "perfect"});
  s.number("gps_rate_hz", &p.gps_rate_hz, open_closed(0.0, 100.0));
  s.number("gps_sigma_ne_m", &p.gps_sigma_ne_m, closed(0.0, 100.0));
  s.number("gps_sigma_d_m", &p.gps_sigma_d_m, closed(0.0, 100.0));
  s.number("gps_time_constant_s", &p.gps_time_constant_s, open_closed(0.0, 1e6));
  s.number("gps_velocity_sigma_mps", &p.gps_velocity_sigma_mps, closed(0.0, 10.0));
  s.degrees("gyro_sigma_deg_s", &p.gyro_sigma_radps, closed(0.0, 50.0));
  s.degrees("attitude_sigma_deg", &p.attitude_sigma_rad, closed(0.0, 50.0));
  s.number("pitot_sigma_pa", &p.pitot_sigma_pa, closed(0.0, 1000.0));
  s.number("baro_sigma_pa", &p.baro_sigma_pa, closed(0.0, 1000.0));
  s.number("air_density_kgm3", &p.air_density_kgm3, open_closed(0.0, 5.0));
  s.number("rangefinder_sigma_m", &p.rangefinder_sigma_m, closed(0.0, 100.0));
  s.number("rangefinder_max_m", &p.rangefinder_max_m, open_closed(0.0, 10000.0));
  bool perfect = false;
  s.boolean("perfect", &perfect);
  if (perfect) {
    for (const char* sigma : {"gps_sigma_ne_m", "gps_sigma_d_m", "gps_velocity_sigma_mps", "gyro_sigma_deg_s", "attitude_sigma_deg",
                              "pitot_sigma_pa", "baro_sigma_pa", "rangefinder_sigma_m"})
      if (s.has(sigma)) fail(fmt::format("sensors.{}: cannot be given with sensors.perfect: true (which zeroes every sigma)", sigma));
    p.gps_sigma_ne_m = p.gps_sigma_d_m = p.gps_velocity_sigma_mps = 0.0;
    p.gyro_sigma_radps = p.attitude_sigma_rad = 0.0;
    p.pitot_sigma_pa = p.baro_sigma_pa = p.rangefinder_sigma_m = 0.0;
  }
}

void read_sim(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("sim");
  if (node == nullptr) return;
  sim::SimParams& p = sc.sim;
  const Section s(*node, "sim",
                  {"dt_s", "max_time_s", "telemetry_rate_hz", "clearance_rate_hz", "clearance_search_m", "stop_on_collision",
                   "real_time"});
  s.number("dt_s", &p.dt_s, open_closed(0.0, 0.1));
  s.number("max_time_s", &p.max_time_s, closed(0.0, 1e6));
  double rate = 0.0;
  if (s.has("telemetry_rate_hz")) {
    s.number("telemetry_rate_hz", &rate, open_closed(0.0, 1000.0));
    p.telemetry_period_s = 1.0 / rate;
  }
  if (s.has("clearance_rate_hz")) {
    s.number("clearance_rate_hz", &rate, open_closed(0.0, 1000.0));
    p.clearance_period_s = 1.0 / rate;
  }
  s.number("clearance_search_m", &p.clearance_search_m, open_closed(0.0, 10000.0));
  s.boolean("stop_on_collision", &p.stop_on_collision);
  s.boolean("real_time", &sc.real_time);
}

// A list of exactly count numbers, each within b, e.g. [WIDTH_N, WIDTH_E]; fails naming the element.
std::vector<double> to_bounded_numbers(const Section& s, std::string_view key, std::size_t count, const Bounds& b,
                                       const char* form) {
  const std::vector<double> v = to_numbers(*s.find(key), s.path(key), count, count, form);
  for (std::size_t k = 0; k < count; ++k)
    if (!b.contains(v[k])) fail(fmt::format("{}[{}] = {} is out of range {}", s.path(key), k, v[k], b.text()));
  return v;
}

// Pop-up obstacles (paper §IV): boxes in the truth, not in the map.
void read_popups(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("popups");
  if (node == nullptr) return;
  if (!node->IsSequence()) fail(fmt::format("popups: expected a list of {{center_ne_m, size_m, height_m}}, got {}", describe(*node)));
  for (std::size_t i = 0; i < node->size(); ++i) {
    const std::string path = fmt::format("popups[{}]", i);
    const Section s((*node)[i], path, {"center_ne_m", "size_m", "height_m", "id"});
    for (const char* key : {"center_ne_m", "size_m", "height_m"})
      if (!s.has(key)) fail(fmt::format("{}.{}: required", path, key));
    sim::PopupBox b;
    const std::vector<double> c = to_bounded_numbers(s, "center_ne_m", 2, closed(-kMaxC, kMaxC), "[N, E] (metres)");
    b.center_ne_m = {c[0], c[1]};
    const std::vector<double> w = to_bounded_numbers(s, "size_m", 2, open_closed(0.0, 10000.0), "[WIDTH_N, WIDTH_E] (metres)");
    b.width_n_m = w[0];
    b.width_e_m = w[1];
    s.number("height_m", &b.height_m, open_closed(0.0, 10000.0));
    s.text("id", &b.id);
    sc.popups.push_back(b);
  }
}

void read_popups_on_path(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("popups_on_path");
  if (node == nullptr) return;
  if (!node->IsSequence())
    fail(fmt::format("popups_on_path: expected a list of {{fraction, size_m, height_m}}, got {}", describe(*node)));
  for (std::size_t i = 0; i < node->size(); ++i) {
    const std::string path = fmt::format("popups_on_path[{}]", i);
    const Section s((*node)[i], path, {"fraction", "size_m", "height_m"});
    for (const char* key : {"fraction", "size_m", "height_m"})
      if (!s.has(key)) fail(fmt::format("{}.{}: required", path, key));
    Scenario::PopupOnPath b;
    s.number("fraction", &b.fraction, closed(0.0, 1.0));
    const std::vector<double> w = to_bounded_numbers(s, "size_m", 2, open_closed(0.0, 10000.0), "[WIDTH_N, WIDTH_E] (metres)");
    b.width_n_m = w[0];
    b.width_e_m = w[1];
    s.number("height_m", &b.height_m, open_closed(0.0, 10000.0));
    sc.popups_on_path.push_back(b);
  }
}

// The laser ranger (paper §IV.A); the section's presence turns it on.
void read_laser(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("laser");
  if (node == nullptr) return;
  aircraft::LaserParams& p = sc.sim.laser;
  const Section s(*node, "laser",
                  {"enabled", "rate_hz", "range_m", "fixed_forward", "fixed_elevation_deg", "azimuth_limit_deg", "elevation_min_deg",
                   "elevation_max_deg", "range_sigma_m", "dropout_probability"});
  sc.sim.laser_enabled = true;
  s.boolean("enabled", &sc.sim.laser_enabled);
  s.number("rate_hz", &p.rate_hz, open_closed(0.0, 1000.0));
  s.number("range_m", &p.reach.range_m, open_closed(0.0, 10000.0));
  s.boolean("fixed_forward", &p.fixed_forward);
  s.degrees("fixed_elevation_deg", &p.fixed_elevation_rad, closed(-90.0, 90.0));
  s.degrees("azimuth_limit_deg", &p.reach.azimuth_limit_rad, closed(0.0, 180.0));
  s.degrees("elevation_min_deg", &p.reach.elevation_min_rad, closed(-90.0, 0.0));
  s.degrees("elevation_max_deg", &p.reach.elevation_max_rad, closed(0.0, 90.0));
  s.number("range_sigma_m", &p.range_sigma_m, closed(0.0, 100.0));
  s.number("dropout_probability", &p.dropout_probability, Bounds{0.0, 1.0, false, true});
}

// The reactive planner (paper §IV.B); needs the laser.
void read_reactive(const Section& top, Scenario& sc) {
  const YAML::Node* node = top.find("reactive");
  if (node == nullptr) return;
  flight::ReactiveParams& p = sc.sim.reactive;
  const Section s(*node, "reactive",
                  {"enabled", "triangle_length_m", "triangle_width_m", "turn_radius_m", "point_capacity",
                   "map_tolerance_m", "map_tolerance_per_m", "map_clearance_m", "below_margin_m", "resume_margin_m", "replan",
                   "replan_iterations", "replan_iterations_per_plan", "replan_rejoins", "replan_obstacle_half_width_m", "replan_obstacle_depth_m",
                   "replan_retry_s", "replan_retry_failed_s", "replan_deep_retry_failed_s", "replan_bounds_margin_m", "replan_kept_hits",
                   "replan_kept_hit_spacing_m", "replan_deep_iterations", "replan_deep_iterations_per_plan",
                   "scan_follows_path", "escape", "climb_angle_deg", "max_climb_m", "climb_over_popups", "probe_depth_m"});
  s.boolean("escape", &p.escape);
  // The last resort's climb: the angle counted on (0: never climb; left out: 60 % of the
  // airframe's steadiest climb) and the most it climbs.
  s.degrees("climb_angle_deg", &p.climb_angle_rad, closed(0.0, 45.0));
  s.number("max_climb_m", &p.max_climb_m, open_closed(0.0, 1000.0));
  // The elevation probe and the climb over a pop-up it finds low enough (docs/reactive.md).
  s.boolean("climb_over_popups", &p.climb_over_popups);
  s.number("probe_depth_m", &p.probe_depth_m, open_closed(0.0, 1000.0));
  s.boolean("scan_follows_path", &p.scan.follow_path);
  s.boolean("enabled", &p.avoid);
  s.boolean("replan", &p.replan.enabled);
  s.whole("replan_iterations", &p.replan.max_iterations, 1, 1000000);
  s.whole("replan_iterations_per_plan", &p.replan.max_iterations_per_plan, 1, 1000000);
  s.whole("replan_rejoins", &p.replan.max_rejoins_tried, 1, 100);
  // 0: no deeper second pass; else at least replan_iterations (checked with the rest, below).
  s.whole("replan_deep_iterations", &p.replan.deep_iterations, 0, 1000000);
  s.whole("replan_deep_iterations_per_plan", &p.replan.deep_iterations_per_plan, 1, 1000000);
  s.number("replan_obstacle_half_width_m", &p.replan.obstacle_half_width_m, open_closed(0.0, 200.0));
  s.number("replan_obstacle_depth_m", &p.replan.obstacle_depth_m, open_closed(0.0, 500.0));
  s.number("replan_retry_s", &p.replan.retry_interval_s, closed(0.0, 60.0));
  s.number("replan_retry_failed_s", &p.replan.retry_failed_s, closed(0.0, 60.0));
  s.number("replan_deep_retry_failed_s", &p.replan.deep_retry_failed_s, closed(0.0, 60.0));
  s.number("replan_bounds_margin_m", &p.replan.bounds_margin_m, closed(0.0, 10000.0));
  s.whole("replan_kept_hits", &p.replan.kept_hits, 0, 10000);
  s.number("replan_kept_hit_spacing_m", &p.replan.kept_hit_spacing_m, open_closed(0.0, 1000.0));
  s.number("triangle_length_m", &p.avoidance.triangle_length_m, open_closed(0.0, 2000.0));
  s.number("triangle_width_m", &p.avoidance.triangle_width_m, open_closed(0.0, 1000.0));
  s.number("turn_radius_m", &p.avoidance.turn_radius_m, open_closed(0.0, 1000.0));
  s.whole("point_capacity", &p.point_capacity, 1, 100000);
  s.number("map_tolerance_m", &p.map_tolerance_m, open_closed(0.0, 50.0));
  s.number("map_tolerance_per_m", &p.map_tolerance_per_m, closed(0.0, 0.2));
  s.number("map_clearance_m", &p.map_clearance_m, closed(0.0, 100.0));
  s.number("below_margin_m", &p.below_margin_m, open_closed(0.0, 1000.0));
  s.number("resume_margin_m", &p.resume_margin_m, closed(0.0, 1000.0));
  if (!sc.sim.laser_enabled && p.avoid) fail("reactive: needs the laser (add a laser section, or set reactive.enabled: false)");
}

Scenario read_scenario(const YAML::Node& root, const std::string& file_label, const std::string& base_dir) {
  if (root.IsNull()) fail("the file is empty (a scenario needs at least world and mission)");
  const Section top(root, "",
                    {"name", "description", "seed", "world", "mission", "planner", "aircraft", "autopilot", "wind", "sensors",
                     "sim", "popups", "popups_on_path", "laser", "reactive"});
  Scenario sc;
  sc.sim.airframe = aircraft::aerosonde_airframe();  // the default of sc.airframe, whatever SimParams says
  sc.file = file_label;
  sc.name = fs::path(file_label).stem().string();
  top.text("name", &sc.name);
  top.text("description", &sc.description);
  top.whole("seed", &sc.seed, 0, std::numeric_limits<std::uint64_t>::max());
  read_world(top, base_dir, sc);
  read_mission(top, sc);
  bool planner_seed_given = false;
  read_planner(top, sc, &planner_seed_given);
  if (!planner_seed_given) sc.planner_seed = sc.seed;
  sc.planner.flight = sc.flight;
  if (std::string why = planning::validate(sc.planner); !why.empty()) fail(under("planner", why));
  read_aircraft(top, base_dir, sc);
  read_autopilot(top, sc);
  read_wind(top, sc);
  read_sensors(top, sc);
  read_sim(top, sc);
  read_popups(top, sc);
  read_popups_on_path(top, sc);
  read_laser(top, sc);
  read_reactive(top, sc);
  sc.sim.seed = sc.seed;

  // The structs' own validators, after the file's ranges (which speak in the file's units).
  if (std::string why = validate(sc.sim.airframe); !why.empty()) fail("aircraft.airframe: " + why);
  if (std::string why = validate(sc.sim.guidance); !why.empty()) fail(under("aircraft.guidance", why));
  if (std::string why = validate(sc.sim.autopilot); !why.empty()) fail(under("autopilot", why));
  if (std::string why = validate(sc.sim.wind); !why.empty()) fail(under("wind", why));
  if (std::string why = validate(sc.sim.sensors); !why.empty()) fail(under("sensors", why));
  if (std::string why = sim::validate(sc.sim); !why.empty()) fail(why);  // names its fields in full
  if (std::string why = sim::validate(sc.popups); !why.empty()) fail(why);
  return sc;
}

}  // namespace

ScenarioLoad parse_scenario(const std::string& yaml_text, const std::string& file_label, const std::string& base_dir) {
  ScenarioLoad out;
  try {
    const YAML::Node root = load_yaml(yaml_text, file_label);
    out.scenario = read_scenario(root, file_label, base_dir);
  } catch (const SyntaxError& e) {
    out.error = e.message;
  } catch (const Failure& e) {
    out.error = fmt::format("{}: {}", file_label, e.what);
  } catch (const YAML::Exception& e) {
    out.error = fmt::format("{}: {}", file_label, e.what());
  } catch (const std::exception& e) {
    out.error = fmt::format("{}: {}", file_label, e.what());
  }
  if (!out.error.empty()) out.scenario.reset();
  return out;
}

ScenarioLoad load_scenario(const std::string& path) {
  ScenarioLoad out;
  std::string text;
  if (!read_text_file(path, &text, &out.error)) return out;
  return parse_scenario(text, path, fs::path(path).parent_path().string());
}

AirframeLoad parse_airframe(const std::string& yaml_text, const std::string& file_label) {
  AirframeLoad out;
  try {
    const YAML::Node root = load_yaml(yaml_text, file_label);
    out.airframe = read_airframe(root, fs::path(file_label).stem().string());
  } catch (const SyntaxError& e) {
    out.error = e.message;
  } catch (const Failure& e) {
    out.error = fmt::format("{}: {}", file_label, e.what);
  } catch (const std::exception& e) {
    out.error = fmt::format("{}: {}", file_label, e.what());
  }
  if (!out.error.empty()) out.airframe.reset();
  return out;
}

AirframeLoad load_airframe(const std::string& path) {
  AirframeLoad out;
  std::string text;
  if (!read_text_file(path, &text, &out.error)) return out;
  return parse_airframe(text, path);
}

AirframeLoad builtin_or_file_airframe(const std::string& name_or_path) {
  if (std::optional<aircraft::Airframe> builtin = aircraft::builtin_airframe(name_or_path)) return {std::move(builtin), {}};
  return load_airframe(name_or_path);
}

}  // namespace mavoid::io
