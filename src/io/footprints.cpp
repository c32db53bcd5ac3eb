#include "mavoid/io/footprints.hpp"
#include "mavoid/io/input_file.hpp"

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_feature.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <set>
#include <unordered_map>
#include <utility>

#include "mavoid/geometry/polygon.hpp"
#include "mavoid/world/geodetic.hpp"

#include "gdal_support.hpp"

namespace mavoid::io {
namespace {

using detail::GdalErrorCapture;
using detail::register_gdal_once;

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())) != 0) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())) != 0) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

// Reads a non-negative decimal number (point or comma) at the front of s and removes it.
std::optional<double> take_number(std::string_view& s) {
  std::string digits;
  std::size_t i = 0;
  bool seen_digit = false;
  bool seen_point = false;
  for (; i < s.size(); ++i) {
    const char ch = s[i];
    if (std::isdigit(static_cast<unsigned char>(ch)) != 0) {
      digits += ch;
      seen_digit = true;
    } else if ((ch == '.' || ch == ',') && !seen_point) {
      digits += '.';
      seen_point = true;
    } else {
      break;
    }
  }
  if (!seen_digit) return std::nullopt;
  s.remove_prefix(i);
  return std::strtod(digits.c_str(), nullptr);
}

// Number of storeys: the leading number of e.g. "3", "2.5" or "3;4" (OSM multi-values).
std::optional<double> parse_levels(std::string_view text) {
  std::string_view s = trim(text);
  auto n = take_number(s);
  if (!n || !(*n > 0.0)) return std::nullopt;
  return n;
}

constexpr double kMetresPerFoot = 0.3048;  // international foot
constexpr double kMetresPerInch = 0.0254;

struct LayerInfo {
  std::unique_ptr<OGRCoordinateTransformation> to_wgs84;  // null: layer in local metres
  bool geographic = false;
  int height_field = -1;
  int levels_field = -1;
  int building_field = -1;
  int other_tags_field = -1;
  int way_id_field = -1;   // OSM driver: closed ways
  int osm_id_field = -1;   // OSM driver: relations
  int id_field = -1;       // GeoJSON "id" and the like
};

struct RingRecord {
  std::vector<std::array<double, 2>> xy;  // (lon, lat) or local (east, north)
  std::string id;
  double height_m = 0.0;
  enum class HeightSource { kAttribute, kLevels, kDefault } source = HeightSource::kDefault;
};

// Collects the outer rings of polygons, multipolygons and collections of them.
void collect_outer_rings(const OGRGeometry& g, std::vector<const OGRLinearRing*>& out) {
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbPolygon: {
      const auto& poly = *g.toPolygon();
      if (poly.getExteriorRing() != nullptr) out.push_back(poly.getExteriorRing());
      break;
    }
    case wkbMultiPolygon:
    case wkbGeometryCollection: {
      for (const OGRGeometry* part : *g.toGeometryCollection()) {
        if (part != nullptr) collect_outer_rings(*part, out);
      }
      break;
    }
    default:
      break;
  }
}

std::optional<std::string> field_text(const OGRFeature& f, int index) {
  if (index < 0 || !f.IsFieldSetAndNotNull(index)) return std::nullopt;
  return std::string(f.GetFieldAsString(index));
}

}  // namespace

// Taller than any building standing (the Burj Khalifa is 828 m): a height above it is a unit or
// data error, not a building.
constexpr double kMaxBuildingHeightM = 2000.0;

std::optional<double> parse_length_m(std::string_view text) {
  std::string_view s = trim(text);
  auto value = take_number(s);
  if (!value) return std::nullopt;
  s = trim(s);
  if (s.empty()) return value;
  if (s.front() == '\'') {
    // Feet and inches, 12'6" (OSM wiki: Map features/Units).
    s.remove_prefix(1);
    s = trim(s);
    double metres = *value * kMetresPerFoot;
    if (s.empty()) return metres;
    auto inches = take_number(s);
    s = trim(s);
    if (!inches || s != "\"") return std::nullopt;
    return metres + *inches * kMetresPerInch;
  }
  const std::string unit = lower(s);
  if (unit == "m" || unit == "metre" || unit == "metres" || unit == "meter" || unit == "meters") {
    return value;
  }
  if (unit == "ft" || unit == "feet" || unit == "foot") return *value * kMetresPerFoot;
  if (unit == "\"" || unit == "in") return *value * kMetresPerInch;
  return std::nullopt;
}

std::map<std::string, std::string> parse_osm_other_tags(std::string_view text) {
  std::map<std::string, std::string> tags;
  std::size_t i = 0;
  auto quoted = [&](std::string& out) {
    while (i < text.size() && text[i] != '"') ++i;
    if (i >= text.size()) return false;
    ++i;
    out.clear();
    while (i < text.size() && text[i] != '"') {
      if (text[i] == '\\' && i + 1 < text.size()) ++i;
      out += text[i++];
    }
    if (i >= text.size()) return false;
    ++i;
    return true;
  };
  std::string key;
  std::string value;
  while (i < text.size()) {
    if (!quoted(key)) break;
    const std::size_t arrow = text.find("=>", i);
    if (arrow == std::string_view::npos) break;
    i = arrow + 2;
    if (!quoted(value)) break;
    tags[key] = value;
  }
  return tags;
}

FootprintLoadResult load_footprints(const std::string& path,
                                    std::optional<world::GeoOrigin> origin,
                                    const world::Terrain* terrain,
                                    const FootprintImportParams& params) {
  FootprintLoadResult result;
  if (!(params.default_height_m > 0.0) || !std::isfinite(params.default_height_m)) {
    result.error = fmt::format("{}: default_height_m must be > 0, got {}", path,
                               params.default_height_m);
    return result;
  }
  if (!(params.metres_per_level > 0.0) || !std::isfinite(params.metres_per_level)) {
    result.error = fmt::format("{}: metres_per_level must be > 0, got {}", path,
                               params.metres_per_level);
    return result;
  }
  if (std::string why = detail::origin_problem(origin, path); !why.empty()) {
    result.error = why;
    return result;
  }
  register_gdal_once();
  GdalErrorCapture gdal;
  std::error_code ec;
  if (std::string why = check_input_file(path, /*allow_folder=*/true); !why.empty()) {
    result.error = why;
    return result;
  }
  if (std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) == 0) {
    result.error = fmt::format("{}: empty file", path);
    return result;
  }
  GDALDatasetUniquePtr ds(GDALDataset::Open(
      path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR));
  if (!ds) {
    result.error = fmt::format("{}: cannot read as a vector file{}", path, gdal.error_suffix());
    return result;
  }
  if (ds->GetLayerCount() == 0) {
    result.error = fmt::format("{}: has no layer", path);
    return result;
  }

  // The OSM driver spreads one file over several layers (points, lines, multilinestrings,
  // multipolygons, other_relations); areas, buildings among them, are all in "multipolygons".
  const bool is_osm = ds->GetDriver() != nullptr &&
                      std::string_view(ds->GetDriver()->GetDescription()) == "OSM";
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);

  std::unordered_map<OGRLayer*, LayerInfo> layers;
  bool any_geographic = false;
  bool any_local = false;
  for (OGRLayer* layer : ds->GetLayers()) {
    if (is_osm && std::string_view(layer->GetName()) != "multipolygons") continue;
    LayerInfo info;
    if (const OGRSpatialReference* srs = layer->GetSpatialRef(); srs != nullptr) {
      info.to_wgs84.reset(OGRCreateCoordinateTransformation(srs, &wgs84));
      if (!info.to_wgs84) {
        result.error = fmt::format("{}: layer {}: no transformation from its CRS to WGS-84{}",
                                   path, layer->GetName(), gdal.error_suffix());
        return result;
      }
      info.geographic = true;
    }
    (info.geographic ? any_geographic : any_local) = true;
    const OGRFeatureDefn* defn = layer->GetLayerDefn();
    info.height_field = defn->GetFieldIndex(params.height_attribute.c_str());
    info.levels_field = defn->GetFieldIndex(params.levels_attribute.c_str());
    info.building_field = defn->GetFieldIndex("building");
    info.other_tags_field = is_osm ? defn->GetFieldIndex("other_tags") : -1;
    info.way_id_field = is_osm ? defn->GetFieldIndex("osm_way_id") : -1;
    info.osm_id_field = is_osm ? defn->GetFieldIndex("osm_id") : -1;
    info.id_field = defn->GetFieldIndex("id");
    layers.emplace(layer, std::move(info));
  }
  if (layers.empty()) {
    result.error = fmt::format("{}: OSM file has no multipolygons layer", path);
    return result;
  }
  if (any_geographic && any_local) {
    result.error = fmt::format(
        "{}: some layers have a CRS and some have none; cannot place them in one frame", path);
    return result;
  }

  std::vector<RingRecord> rings;
  auto skip = [&](const std::string& why) {
    ++result.skipped;
    result.warnings.push_back(fmt::format("{}: {}; skipped", path, why));
  };

  // Dataset-level reading (GDAL RFC 66) is the order the OSM driver needs; for other drivers
  // it walks the layers one after the other.
  ds->ResetReading();
  for (;;) {
    OGRLayer* layer = nullptr;
    std::unique_ptr<OGRFeature> feature(ds->GetNextFeature(&layer, nullptr, nullptr, nullptr));
    if (!feature) break;
    auto it = layers.find(layer);
    if (it == layers.end()) continue;
    const LayerInfo& info = it->second;

    std::map<std::string, std::string> tags;
    if (auto other = field_text(*feature, info.other_tags_field)) tags = parse_osm_other_tags(*other);
    auto tag = [&](int field, const std::string& key) -> std::optional<std::string> {
      if (auto v = field_text(*feature, field)) return v;
      if (auto t = tags.find(key); t != tags.end()) return t->second;
      return std::nullopt;
    };

    std::string id;
    if (auto way = field_text(*feature, info.way_id_field)) {
      id = "way/" + *way;
    } else if (auto rel = field_text(*feature, info.osm_id_field)) {
      id = "relation/" + *rel;
    } else if (auto plain = field_text(*feature, info.id_field)) {
      id = *plain;
    } else {
      id = fmt::format("{}:{}", layer->GetName(), feature->GetFID());
    }

    if (params.only_buildings && (info.building_field >= 0 || info.other_tags_field >= 0)) {
      const auto building = tag(info.building_field, "building");
      if (!building || lower(trim(*building)) == "no") continue;
    }

    const OGRGeometry* geom = feature->GetGeometryRef();
    if (geom == nullptr || geom->IsEmpty()) {
      skip(fmt::format("feature {} has no geometry", id));
      continue;
    }
    std::unique_ptr<OGRGeometry> linear;
    if (geom->hasCurveGeometry()) {
      linear.reset(geom->getLinearGeometry());
      geom = linear.get();
    }
    std::vector<const OGRLinearRing*> outer;
    collect_outer_rings(*geom, outer);
    if (outer.empty()) {
      skip(fmt::format("feature {} is a {}, not a polygon", id, geom->getGeometryName()));
      continue;
    }

    double height_m = 0.0;
    bool have_height = false;
    auto source = RingRecord::HeightSource::kDefault;
    if (auto h = tag(info.height_field, params.height_attribute)) {
      if (auto metres = parse_length_m(*h); metres && *metres > 0.0 && *metres <= kMaxBuildingHeightM) {
        height_m = *metres;
        have_height = true;
        source = RingRecord::HeightSource::kAttribute;
      } else {
        result.warnings.push_back(fmt::format(
            "{}: feature {}: field '{}' = '{}' is not a height in (0, {:g}] m; ignored", path, id,
            params.height_attribute, *h, kMaxBuildingHeightM));
      }
    }
    if (!have_height) {
      if (auto lv = tag(info.levels_field, params.levels_attribute)) {
        if (auto levels = parse_levels(*lv)) {
          height_m = *levels * params.metres_per_level;
          have_height = true;
          source = RingRecord::HeightSource::kLevels;
        } else {
          result.warnings.push_back(fmt::format(
              "{}: feature {}: field '{}' = '{}' is not a positive number; ignored", path, id,
              params.levels_attribute, *lv));
        }
      }
    }
    if (!have_height) height_m = params.default_height_m;

    for (std::size_t k = 0; k < outer.size(); ++k) {
      RingRecord rec;
      rec.id = outer.size() > 1 ? fmt::format("{}#{}", id, k + 1) : id;
      rec.height_m = height_m;
      rec.source = source;
      const OGRLinearRing& ring = *outer[k];
      const int n = ring.getNumPoints();
      std::vector<double> xs(static_cast<std::size_t>(n));
      std::vector<double> ys(static_cast<std::size_t>(n));
      for (int p = 0; p < n; ++p) {
        xs[static_cast<std::size_t>(p)] = ring.getX(p);
        ys[static_cast<std::size_t>(p)] = ring.getY(p);
      }
      if (info.to_wgs84 && n > 0 && !info.to_wgs84->Transform(n, xs.data(), ys.data())) {
        skip(fmt::format("feature {}: cannot transform its ring to WGS-84", rec.id));
        continue;
      }
      // After the transform xs, ys are longitude and latitude (traditional GIS order).
      bool on_earth = true;
      for (std::size_t p = 0; p < xs.size() && on_earth; ++p)
        on_earth = std::abs(ys[p]) <= 90.0 && std::abs(xs[p]) <= 180.0 && std::isfinite(xs[p]) && std::isfinite(ys[p]);
      if (info.to_wgs84 && !on_earth) {
        skip(fmt::format("feature {}: a point lies off the Earth (latitude outside [-90, 90] or longitude outside "
                         "[-180, 180] degrees)",
                         rec.id));
        continue;
      }
      for (std::size_t p = 0; p < xs.size(); ++p) rec.xy.push_back({xs[p], ys[p]});
      rings.push_back(std::move(rec));
    }
  }
  for (const std::string& w : gdal.warnings()) {
    result.warnings.push_back(fmt::format("{}: GDAL: {}", path, w));
  }

  std::optional<world::LocalFrame> frame;
  if (any_geographic) {
    if (!origin) {
      geometry::Box2 lon_lat;
      for (const auto& rec : rings) {
        for (const auto& p : rec.xy) lon_lat.extend(geometry::Vec2(p[0], p[1]));
      }
      if (!lon_lat.empty()) {
        const geometry::Vec2 c = 0.5 * (lon_lat.min + lon_lat.max);
        origin = world::GeoOrigin{c.y(), c.x(), 0.0};
      }
    }
    if (origin) frame.emplace(*origin);
  }
  result.origin = origin;

  // Vertices closer than this are one vertex: far below survey accuracy, far above rounding.
  constexpr double kSameVertexM = 1e-3;
  for (const auto& rec : rings) {
    geometry::Polygon2 poly;
    for (const auto& p : rec.xy) {
      const geometry::Vec2 ne =
          frame ? geometry::horizontal(frame->to_ned(p[1], p[0], frame->origin().alt_m))
                : geometry::Vec2(p[1], p[0]);
      if (!poly.vertices.empty() && (poly.vertices.back() - ne).norm() < kSameVertexM) continue;
      poly.vertices.push_back(ne);
    }
    while (poly.vertices.size() > 1 &&
           (poly.vertices.back() - poly.vertices.front()).norm() < kSameVertexM) {
      poly.vertices.pop_back();
    }
    if (poly.vertices.size() < 3) {
      skip(fmt::format("feature {}: ring has {} distinct vertices, fewer than 3", rec.id,
                       poly.vertices.size()));
      continue;
    }
    if (!geometry::is_simple(poly)) {
      skip(fmt::format("feature {}: ring crosses itself", rec.id));
      continue;
    }
    if (!std::isfinite(poly.signed_area()) || std::abs(poly.signed_area()) < 1e-6) {
      skip(fmt::format("feature {}: ring has no area", rec.id));
      continue;
    }
    world::Building b;
    b.base_alt_m = terrain != nullptr ? terrain->height_at(poly.centroid()) : 0.0;
    b.top_alt_m = b.base_alt_m + rec.height_m;
    b.footprint = std::move(poly);
    b.id = rec.id;
    switch (rec.source) {
      case RingRecord::HeightSource::kAttribute: ++result.heights_from_attribute; break;
      case RingRecord::HeightSource::kLevels: ++result.heights_from_levels; break;
      case RingRecord::HeightSource::kDefault: ++result.heights_by_default; break;
    }
    result.buildings.push_back(std::move(b));
  }
  if (result.buildings.empty()) {
    result.warnings.push_back(fmt::format("{}: no building footprint found", path));
  }
  return result;
}

}  // namespace mavoid::io
