#include "mavoid/io/world_json.hpp"
#include "mavoid/io/input_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace mavoid::io {

namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;
using geometry::Vec2;

constexpr const char* kFormat = "mavoid-world";
constexpr int kVersion = 1;
constexpr double kMaxC = kMaxWorldCoordinate_m;
// The origin's height above mean sea level: from below the Dead Sea shore to far above any aircraft.
constexpr double kMaxOriginAlt_m = 1.0e5;

// ---------------------------------------------------------------------------------- writing

// Building ids come from other files (OSM, GeoJSON) and may hold bytes that are not UTF-8;
// replacing them keeps the writer from throwing.
std::string compact(const ojson& v) { return v.dump(-1, ' ', false, ojson::error_handler_t::replace); }

std::string indent_str(int n) { return std::string(static_cast<std::size_t>(n), ' '); }

// One key per line, values compact; heights_m broken into one line per grid row so that large
// grids stay readable in an editor.
void emit_object(std::string& out, const ojson& obj, int indent, std::size_t row_length) {
  out += "{\n";
  std::size_t k = 0;
  for (auto it = obj.begin(); it != obj.end(); ++it, ++k) {
    out += indent_str(indent + 2) + compact(ojson(it.key())) + ": ";
    const ojson& v = it.value();
    if (it.key() == "heights_m" && v.is_array() && row_length > 0 && !v.empty()) {
      out += "[\n";
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i % row_length == 0) out += indent_str(indent + 4);
        out += compact(v[i]);
        if (i + 1 < v.size()) out += (i + 1) % row_length == 0 ? ",\n" : ", ";
      }
      out += "\n" + indent_str(indent + 2) + "]";
    } else if (it.key() == "buildings" && v.is_array() && !v.empty()) {
      out += "[\n";
      for (std::size_t i = 0; i < v.size(); ++i) {
        out += indent_str(indent + 4) + compact(v[i]);
        out += i + 1 < v.size() ? ",\n" : "\n";
      }
      out += indent_str(indent + 2) + "]";
    } else if (v.is_object() && !v.empty()) {
      emit_object(out, v, indent + 2, row_length);
    } else {
      out += compact(v);
    }
    out += k + 1 < obj.size() ? ",\n" : "\n";
  }
  out += indent_str(indent) + "}";
}

ojson city_params_json(const world::CityParams& p) {
  ojson g;
  g["type"] = "city";
  g["street_width_m"] = p.street_width_m;
  g["building_width_m"] = p.building_width_m;
  g["mean_height_m"] = p.mean_height_m;
  g["height_sd_m"] = p.height_sd_m;
  g["blocks_per_side"] = p.blocks_per_side;
  g["built_fraction"] = p.built_fraction;
  g["min_height_m"] = p.min_height_m;
  g["seed"] = p.seed;
  g["headroom_m"] = p.headroom_m;
  return g;
}

// ---------------------------------------------------------------------------------- reading

// Thrown inside the parser only; read_world_json turns it into WorldReadResult::error.
struct FieldError {
  std::string field;
  std::string what;
};

[[noreturn]] void fail(const std::string& field, std::string what) {
  throw FieldError{field.empty() ? std::string("(top level)") : field, std::move(what)};
}

std::string member_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}
std::string index_path(const std::string& parent, std::size_t i) {
  return fmt::format("{}[{}]", parent, i);
}

const char* type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::binary: return "binary data";
    case json::value_t::discarded: return "nothing";
    default: return "a number";
  }
}

void expect_object(const json& j, const std::string& path) {
  if (!j.is_object()) fail(path, fmt::format("expected an object, got {}", type_name(j)));
}

void expect_keys(const json& obj, const std::string& path, std::initializer_list<std::string_view> allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool known = false;
    for (std::string_view a : allowed) known = known || it.key() == a;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(member_path(path, it.key()), fmt::format("unknown field (allowed here: {})", list));
    }
  }
}

const json& require(const json& obj, const std::string& path, std::string_view key) {
  const auto it = obj.find(key);
  if (it == obj.end()) fail(member_path(path, key), "missing (required)");
  return *it;
}

const json* optional_member(const json& obj, std::string_view key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

double number(const json& j, const std::string& path, double lo, double hi) {
  if (!j.is_number()) fail(path, fmt::format("expected a finite number, got {}", type_name(j)));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "expected a finite number");
  if (!(v >= lo && v <= hi)) fail(path, fmt::format("{} is out of range: allowed {} to {}", v, lo, hi));
  return v;
}

double number_member(const json& obj, const std::string& path, std::string_view key, double lo, double hi) {
  return number(require(obj, path, key), member_path(path, key), lo, hi);
}

// A whole number; 3.0 is accepted as 3 since some writers do not keep the distinction.
std::uint64_t whole(const json& j, const std::string& path, std::uint64_t lo, std::uint64_t hi) {
  const std::string range = fmt::format("allowed {} to {}", lo, hi);
  std::uint64_t v = 0;
  if (j.is_number_unsigned()) {
    v = j.get<std::uint64_t>();
  } else if (j.is_number_integer()) {
    fail(path, fmt::format("{} is out of range: {}", j.get<std::int64_t>(), range));
  } else if (j.is_number_float()) {
    const double d = j.get<double>();
    if (!(std::isfinite(d) && d == std::floor(d) && d >= 0.0 && d <= 9.0e15))
      fail(path, fmt::format("expected a whole number, got {}; {}", d, range));
    v = static_cast<std::uint64_t>(d);
  } else {
    fail(path, fmt::format("expected a whole number, got {}", type_name(j)));
  }
  if (v < lo || v > hi) fail(path, fmt::format("{} is out of range: {}", v, range));
  return v;
}

std::string text(const json& j, const std::string& path) {
  if (!j.is_string()) fail(path, fmt::format("expected a string, got {}", type_name(j)));
  return j.get<std::string>();
}

world::WorldBounds read_bounds(const json& j, const std::string& path) {
  expect_object(j, path);
  expect_keys(j, path, {"north_min_m", "north_max_m", "east_min_m", "east_max_m", "alt_min_m", "alt_max_m"});
  world::WorldBounds b;
  const double n0 = number_member(j, path, "north_min_m", -kMaxC, kMaxC);
  const double n1 = number_member(j, path, "north_max_m", -kMaxC, kMaxC);
  const double e0 = number_member(j, path, "east_min_m", -kMaxC, kMaxC);
  const double e1 = number_member(j, path, "east_max_m", -kMaxC, kMaxC);
  const double a0 = number_member(j, path, "alt_min_m", -kMaxC, kMaxC);
  const double a1 = number_member(j, path, "alt_max_m", -kMaxC, kMaxC);
  if (!(n1 > n0)) fail(member_path(path, "north_max_m"), fmt::format("must be greater than north_min_m ({}), got {}", n0, n1));
  if (!(e1 > e0)) fail(member_path(path, "east_max_m"), fmt::format("must be greater than east_min_m ({}), got {}", e0, e1));
  if (!(a1 > a0)) fail(member_path(path, "alt_max_m"), fmt::format("must be greater than alt_min_m ({}), got {}", a0, a1));
  b.horizontal.extend(Vec2(n0, e0));
  b.horizontal.extend(Vec2(n1, e1));
  b.min_alt_m = a0;
  b.max_alt_m = a1;
  return b;
}

world::GeoOrigin read_origin(const json& j, const std::string& path) {
  expect_object(j, path);
  expect_keys(j, path, {"lat_deg", "lon_deg", "alt_m"});
  world::GeoOrigin o;
  o.lat_deg = number_member(j, path, "lat_deg", -90.0, 90.0);
  o.lon_deg = number_member(j, path, "lon_deg", -180.0, 180.0);
  o.alt_m = number_member(j, path, "alt_m", -kMaxOriginAlt_m, kMaxOriginAlt_m);
  return o;
}

world::HeightGrid read_grid(const json& j, const std::string& path) {
  expect_keys(j, path, {"type", "north_of_row0_m", "east_of_col0_m", "spacing_north_m", "spacing_east_m", "rows",
                        "cols", "heights_m", "placement"});
  world::HeightGrid g;
  g.north_of_row0_m = number_member(j, path, "north_of_row0_m", -kMaxC, kMaxC);
  g.east_of_col0_m = number_member(j, path, "east_of_col0_m", -kMaxC, kMaxC);
  // Positive, and small enough that the grid's far edge stays a finite coordinate.
  auto spacing = [&](std::string_view key) {
    const double s = number_member(j, path, key, 0.0, kMaxC);
    if (!(s > 0.0)) fail(member_path(path, key), fmt::format("must be greater than 0, got {}", s));
    return s;
  };
  g.spacing_north_m = spacing("spacing_north_m");
  g.spacing_east_m = spacing("spacing_east_m");
  const json& heights = require(j, path, "heights_m");
  const std::string hpath = member_path(path, "heights_m");
  if (!heights.is_array()) fail(hpath, fmt::format("expected an array of numbers, got {}", type_name(heights)));
  // rows and cols can be no larger than the number of values, which also rules out overflow
  // in rows * cols.
  const std::uint64_t n_values = std::max<std::uint64_t>(heights.size(), 2);
  g.rows = static_cast<std::size_t>(whole(require(j, path, "rows"), member_path(path, "rows"), 2, n_values));
  g.cols = static_cast<std::size_t>(whole(require(j, path, "cols"), member_path(path, "cols"), 2, n_values));
  if (g.rows > heights.size() / g.cols || g.rows * g.cols != heights.size()) {
    fail(hpath, fmt::format("has {} values; rows * cols = {} x {} are needed", heights.size(), g.rows, g.cols));
  }
  g.heights_m.reserve(heights.size());
  for (std::size_t i = 0; i < heights.size(); ++i) {
    g.heights_m.push_back(number(heights[i], fmt::format("{}[{}] (row {}, col {})", hpath, i, i / g.cols, i % g.cols),
                                 -kMaxC, kMaxC));
  }
  if (std::string why = world::validate(g); !why.empty()) fail(path, why);
  return g;
}

// A raster kept in its own grid: the lattice that places its posts in the local frame.
world::GridPlacement read_placement(const json& j, const std::string& path) {
  expect_object(j, path);
  expect_keys(j, path, {"south_m", "west_m", "step_m", "rows", "cols", "nodes_uv", "extent", "max_error_m"});
  world::GridPlacement p;
  p.south_m = number_member(j, path, "south_m", -kMaxC, kMaxC);
  p.west_m = number_member(j, path, "west_m", -kMaxC, kMaxC);
  p.step_m = number_member(j, path, "step_m", 0.0, kMaxC);
  if (!(p.step_m > 0.0)) fail(member_path(path, "step_m"), fmt::format("must be greater than 0, got {}", p.step_m));
  p.max_error_m = number_member(j, path, "max_error_m", 0.0, kMaxC);
  const json& uv = require(j, path, "nodes_uv");
  const std::string uvpath = member_path(path, "nodes_uv");
  if (!uv.is_array()) fail(uvpath, fmt::format("expected an array of numbers, got {}", type_name(uv)));
  const std::uint64_t n_nodes = std::max<std::uint64_t>(uv.size() / 2, 2);
  p.rows = static_cast<std::size_t>(whole(require(j, path, "rows"), member_path(path, "rows"), 2, n_nodes));
  p.cols = static_cast<std::size_t>(whole(require(j, path, "cols"), member_path(path, "cols"), 2, n_nodes));
  if (p.rows > uv.size() / 2 / p.cols || 2 * p.rows * p.cols != uv.size())
    fail(uvpath, fmt::format("has {} values; 2 x rows x cols = 2 x {} x {} are needed", uv.size(), p.rows, p.cols));
  for (std::size_t i = 0; i < uv.size(); i += 2)
    p.nodes.push_back({number(uv[i], index_path(uvpath, i), -kMaxC, kMaxC), number(uv[i + 1], index_path(uvpath, i + 1), -kMaxC, kMaxC)});
  const json& ext = require(j, path, "extent");
  const std::string epath = member_path(path, "extent");
  expect_object(ext, epath);
  expect_keys(ext, epath, {"north_min_m", "north_max_m", "east_min_m", "east_max_m"});
  p.extent.extend(Vec2(number_member(ext, epath, "north_min_m", -kMaxC, kMaxC), number_member(ext, epath, "east_min_m", -kMaxC, kMaxC)));
  p.extent.extend(Vec2(number_member(ext, epath, "north_max_m", -kMaxC, kMaxC), number_member(ext, epath, "east_max_m", -kMaxC, kMaxC)));
  if (std::string why = world::validate(p); !why.empty()) fail(path, why);
  return p;
}

// Returns the terrain; fills dem_paths for a "dem" terrain (flat until the caller loads the rasters).
world::Terrain read_terrain(const json& j, const std::string& path, std::vector<std::string>& dem_paths) {
  expect_object(j, path);
  const std::string type = text(require(j, path, "type"), member_path(path, "type"));
  if (type == "flat") {
    expect_keys(j, path, {"type", "height_m"});
    return world::Terrain::flat(number_member(j, path, "height_m", -kMaxC, kMaxC));
  }
  if (type == "grid") {
    world::HeightGrid g = read_grid(j, path);
    if (!j.contains("placement")) return world::Terrain::from_grid(std::move(g));
    return world::Terrain::from_raster(std::move(g), read_placement(j["placement"], member_path(path, "placement")));
  }
  if (type == "dem") {
    expect_keys(j, path, {"type", "paths"});
    const json& paths = require(j, path, "paths");
    const std::string ppath = member_path(path, "paths");
    if (!paths.is_array() || paths.empty())
      fail(ppath, fmt::format("expected a non-empty array of file names, got {}", type_name(paths)));
    for (std::size_t i = 0; i < paths.size(); ++i) {
      std::string p = text(paths[i], index_path(ppath, i));
      if (p.empty()) fail(index_path(ppath, i), "expected a file name, got an empty string");
      dem_paths.push_back(std::move(p));
    }
    return world::Terrain::flat(0.0);
  }
  fail(member_path(path, "type"), fmt::format("\"{}\" is not a terrain type (allowed: \"flat\", \"grid\", \"dem\")", type));
}

geometry::Polygon2 read_footprint(const json& j, const std::string& path) {
  if (!j.is_array()) fail(path, fmt::format("expected an array of [north_m, east_m] vertices, got {}", type_name(j)));
  if (j.size() < 3) fail(path, fmt::format("has {} vertices; at least 3 are needed", j.size()));
  geometry::Polygon2 poly;
  poly.vertices.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string vpath = index_path(path, i);
    const json& v = j[i];
    if (!v.is_array() || v.size() != 2)
      fail(vpath, fmt::format("expected a [north_m, east_m] pair, got {}{}", type_name(v),
                              v.is_array() ? fmt::format(" of {} values", v.size()) : std::string()));
    const double n = number(v[0], index_path(vpath, 0), -kMaxC, kMaxC);
    const double e = number(v[1], index_path(vpath, 1), -kMaxC, kMaxC);
    poly.vertices.emplace_back(n, e);
  }
  if (!geometry::is_simple(poly))
    fail(path, "edges cross each other or a vertex repeats; a footprint must be a simple polygon");
  // is_simple does not see a triangle folded onto a line.
  if (!(std::abs(poly.signed_area()) > 0.0)) fail(path, "encloses no area");
  return poly;
}

world::Building read_building(const json& j, const std::string& path) {
  expect_object(j, path);
  expect_keys(j, path, {"id", "footprint", "base_alt_m", "top_alt_m"});
  world::Building b;
  if (const json* id = optional_member(j, "id")) b.id = text(*id, member_path(path, "id"));
  b.footprint = read_footprint(require(j, path, "footprint"), member_path(path, "footprint"));
  b.base_alt_m = number_member(j, path, "base_alt_m", -kMaxC, kMaxC);
  b.top_alt_m = number_member(j, path, "top_alt_m", -kMaxC, kMaxC);
  if (!(b.top_alt_m > b.base_alt_m))
    fail(member_path(path, "top_alt_m"),
         fmt::format("must be above base_alt_m ({}), got {}", b.base_alt_m, b.top_alt_m));
  return b;
}

world::CityParams read_generator(const json& j, const std::string& path) {
  expect_object(j, path);
  expect_keys(j, path, {"type", "street_width_m", "building_width_m", "mean_height_m", "height_sd_m",
                        "blocks_per_side", "built_fraction", "min_height_m", "seed", "headroom_m"});
  const std::string type = text(require(j, path, "type"), member_path(path, "type"));
  if (type != "city") fail(member_path(path, "type"), fmt::format("\"{}\" is not a generator (allowed: \"city\")", type));
  // Absent fields take the generator's defaults; validate(CityParams) owns the ranges.
  world::CityParams p;
  auto num = [&](std::string_view key, double& out) {
    if (const json* v = optional_member(j, key)) out = number(*v, member_path(path, key), -kMaxC, kMaxC);
  };
  num("street_width_m", p.street_width_m);
  num("building_width_m", p.building_width_m);
  num("mean_height_m", p.mean_height_m);
  num("height_sd_m", p.height_sd_m);
  num("built_fraction", p.built_fraction);
  num("min_height_m", p.min_height_m);
  num("headroom_m", p.headroom_m);
  if (const json* v = optional_member(j, "blocks_per_side"))
    p.blocks_per_side = static_cast<int>(whole(*v, member_path(path, "blocks_per_side"), 1, 1000));
  if (const json* v = optional_member(j, "seed"))
    p.seed = whole(*v, member_path(path, "seed"), 0, std::numeric_limits<std::uint64_t>::max());
  if (std::string why = world::validate(p); !why.empty()) fail(path, why);
  return p;
}

WorldReadResult parse(const json& root) {
  WorldReadResult r;
  expect_object(root, "");
  expect_keys(root, "", {"format", "version", "description", "bounds", "origin", "terrain", "buildings", "generator"});
  const std::string format = text(require(root, "", "format"), "format");
  if (format != kFormat) fail("format", fmt::format("expected \"{}\", got \"{}\"", kFormat, format));
  const std::uint64_t version = whole(require(root, "", "version"), "version", 0, 1u << 30);
  if (version != kVersion)
    fail("version", fmt::format("{} is not supported (this reader knows version {})", version, kVersion));
  if (const json* d = optional_member(root, "description")) text(*d, "description");

  const world::WorldBounds bounds = read_bounds(require(root, "", "bounds"), "bounds");
  std::optional<world::GeoOrigin> origin;
  if (const json* o = optional_member(root, "origin")) origin = read_origin(*o, "origin");
  world::Terrain terrain = read_terrain(require(root, "", "terrain"), "terrain", r.dem_paths);

  const json& bj = require(root, "", "buildings");
  if (!bj.is_array()) fail("buildings", fmt::format("expected an array, got {}", type_name(bj)));
  std::vector<world::Building> buildings;
  buildings.reserve(bj.size());
  for (std::size_t i = 0; i < bj.size(); ++i) buildings.push_back(read_building(bj[i], index_path("buildings", i)));

  if (const json* g = optional_member(root, "generator")) r.generator = read_generator(*g, "generator");

  world::World w(bounds, std::move(terrain), std::move(buildings), origin);
  // The world layer's own check is the last word (terrain covering the bounds, among others);
  // its messages start with the field path already.
  if (std::string why = world::validate(w); !why.empty()) throw FieldError{"", why};
  r.world = std::move(w);
  return r;
}

}  // namespace

std::string world_to_json(const world::World& w, const std::optional<world::CityParams>& generator) {
  try {
    ojson root;
    root["format"] = kFormat;
    root["version"] = kVersion;
    const world::WorldBounds& b = w.bounds();
    ojson& bounds = root["bounds"];
    bounds["north_min_m"] = b.horizontal.min.x();
    bounds["north_max_m"] = b.horizontal.max.x();
    bounds["east_min_m"] = b.horizontal.min.y();
    bounds["east_max_m"] = b.horizontal.max.y();
    bounds["alt_min_m"] = b.min_alt_m;
    bounds["alt_max_m"] = b.max_alt_m;
    if (w.origin()) {
      root["origin"] = {{"lat_deg", w.origin()->lat_deg}, {"lon_deg", w.origin()->lon_deg}, {"alt_m", w.origin()->alt_m}};
    }
    std::size_t row_length = 0;
    ojson& terrain = root["terrain"];
    if (w.terrain().is_flat()) {
      terrain["type"] = "flat";
      terrain["height_m"] = w.terrain().flat_height_m();
    } else {
      const world::HeightGrid& g = w.terrain().grid();
      terrain["type"] = "grid";
      terrain["north_of_row0_m"] = g.north_of_row0_m;
      terrain["east_of_col0_m"] = g.east_of_col0_m;
      terrain["spacing_north_m"] = g.spacing_north_m;
      terrain["spacing_east_m"] = g.spacing_east_m;
      terrain["rows"] = g.rows;
      terrain["cols"] = g.cols;
      terrain["heights_m"] = g.heights_m;
      row_length = g.cols;
      if (const auto& p = w.terrain().placement()) {
        ojson& placement = terrain["placement"];
        placement["south_m"] = p->south_m;
        placement["west_m"] = p->west_m;
        placement["step_m"] = p->step_m;
        placement["rows"] = p->rows;
        placement["cols"] = p->cols;
        ojson uv = ojson::array();
        for (const world::GridCoord& n : p->nodes) {
          uv.push_back(n.u);
          uv.push_back(n.v);
        }
        placement["nodes_uv"] = std::move(uv);
        placement["extent"] = {{"north_min_m", p->extent.min.x()}, {"north_max_m", p->extent.max.x()},
                               {"east_min_m", p->extent.min.y()}, {"east_max_m", p->extent.max.y()}};
        placement["max_error_m"] = p->max_error_m;
      }
    }
    ojson& buildings = root["buildings"] = ojson::array();
    for (const world::Building& bd : w.buildings()) {
      ojson fp = ojson::array();
      for (const Vec2& v : bd.footprint.vertices) fp.push_back({v.x(), v.y()});
      buildings.push_back({{"id", bd.id}, {"footprint", std::move(fp)}, {"base_alt_m", bd.base_alt_m},
                           {"top_alt_m", bd.top_alt_m}});
    }
    if (generator) root["generator"] = city_params_json(*generator);
    std::string out;
    emit_object(out, root, 0, row_length);
    out += "\n";
    return out;
  } catch (const std::exception&) {
    // Only allocation can fail here; an empty text is then the honest answer.
    return {};
  }
}

WorldReadResult read_world_json(const std::string& text, const std::string& file_name) {
  WorldReadResult r;
  try {
    json root;
    try {
      root = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
      // e.what() reads "[json.exception.parse_error.101] parse error at line 3, column 7: ...".
      std::string what = e.what();
      if (const auto pos = what.find("] "); what.rfind("[json.exception", 0) == 0 && pos != std::string::npos)
        what = what.substr(pos + 2);
      r.error = fmt::format("{}: not valid JSON: {}", file_name, what);
      return r;
    }
    r = parse(root);
  } catch (const FieldError& e) {
    r = {};
    r.error = e.field.empty() ? fmt::format("{}: {}", file_name, e.what) : fmt::format("{}: {}: {}", file_name, e.field, e.what);
  } catch (const std::exception& e) {
    r = {};
    r.error = fmt::format("{}: {}", file_name, e.what());
  } catch (...) {
    r = {};
    r.error = fmt::format("{}: unexpected error while reading the world", file_name);
  }
  return r;
}

WorldReadResult load_world_file(const std::string& path) {
  try {
    std::string text;
    if (std::string error; !read_input_file(path, kMaxWorldFileBytes, &text, &error)) {
      WorldReadResult r;
      r.error = error;
      return r;
    }
    WorldReadResult r = read_world_json(text, path);
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    for (std::string& p : r.dem_paths) {
      const std::filesystem::path dem(p);
      if (dem.is_relative()) p = (folder / dem).string();
    }
    return r;
  } catch (const std::exception& e) {
    WorldReadResult r;
    r.error = fmt::format("{}: {}", path, e.what());
    return r;
  }
}

}  // namespace mavoid::io
