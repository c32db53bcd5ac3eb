#include "mavoid/ground/world_sources.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "mavoid/io/dem.hpp"
#include "mavoid/io/footprints.hpp"
#include "mavoid/io/world_json.hpp"

namespace mavoid::ground {

namespace fs = std::filesystem;
using geometry::Box2;
using geometry::Vec2;

WorldSources world_sources_of(const io::Scenario& sc) {
  WorldSources w;
  switch (sc.world_kind) {
    case io::Scenario::WorldKind::kFile: w.world_file = sc.world_file; break;
    case io::Scenario::WorldKind::kCity: w.city = sc.city.value_or(world::CityParams{}); break;
    case io::Scenario::WorldKind::kImport:
      w.dem_files = sc.dem_paths;
      w.buildings_file = sc.buildings_file;
      break;
  }
  w.origin = sc.origin;
  w.dem_spacing_m = sc.dem_spacing_m;
  w.default_building_height_m = sc.default_building_height_m;
  return w;
}

namespace {

// The world the planner sees with --dem-spacing: the truth's buildings over a coarser grid
// that bounds its terrain from above, with a note of the height that costs.
std::optional<world::World> planning_world_over(const world::World& truth, double spacing_m,
                                                std::vector<std::string>& notes, std::string& why) {
  const world::Terrain& t = truth.terrain();
  const Box2 ext = t.extent();
  const double cells = std::ceil((ext.max.x() - ext.min.x()) / spacing_m + 1.0) * std::ceil((ext.max.y() - ext.min.y()) / spacing_m + 1.0);
  if (cells > io::kMaxDemCells) {
    why = fmt::format("the terrain ({:.0f} x {:.0f} m) would become {:.3g} posts, more than the {:.0e} a terrain may hold; "
                      "the finest spacing for it is {:.3g} m",
                      ext.max.y() - ext.min.y(), ext.max.x() - ext.min.x(), cells, io::kMaxDemCells,
                      std::sqrt((ext.max.x() - ext.min.x()) * (ext.max.y() - ext.min.y()) / io::kMaxDemCells) * 1.01);
    return std::nullopt;
  }
  world::Terrain bound = world::Terrain::from_grid(world::upper_bound_grid(t, spacing_m, io::kMaxDemCells));
  // The margin it costs, at the planning grid's posts and cell centres inside the terrain.
  std::vector<double> above;
  const world::HeightGrid& g = bound.grid();
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      for (const double half : {0.0, 0.5}) {
        const Vec2 p(g.north_of_row0_m - (static_cast<double>(r) + half) * spacing_m,
                     g.east_of_col0_m + (static_cast<double>(c) + half) * spacing_m);
        if (ext.contains(p)) above.push_back(bound.height_at(p) - t.height_at(p));
      }
    }
  }
  if (!above.empty()) {
    std::sort(above.begin(), above.end());
    notes.push_back(fmt::format("--dem-spacing {:g} m: the planner flies over a grid that bounds the raster from above, "
                                "a median {:.1f} m and at most {:.1f} m over it; the simulator flies the raster itself",
                                spacing_m, above[above.size() / 2], above.back()));
  }
  world::World planning(truth.bounds(), std::move(bound), truth.buildings(), truth.origin());
  if (std::string bad = world::validate(planning); !bad.empty()) {
    why = bad;
    return std::nullopt;
  }
  return planning;
}

}  // namespace

LoadedWorld load_world(const WorldSources& o) {
  LoadedWorld out;
  if (!(o.dem_spacing_m >= 0.0 && o.dem_spacing_m <= 1e4)) {
    out.error = fmt::format("--dem-spacing {} is out of range [0, 10000] m (0: plan over the raster itself)", o.dem_spacing_m);
    return out;
  }
  std::optional<world::GeoOrigin> origin = o.origin;
  if (origin && !(std::abs(origin->lat_deg) <= 90.0 && std::abs(origin->lon_deg) <= 180.0 && std::isfinite(origin->alt_m))) {
    out.error = fmt::format("origin {}, {}, {}: expected |latitude| <= 90 deg, |longitude| <= 180 deg and a finite altitude",
                            origin->lat_deg, origin->lon_deg, origin->alt_m);
    return out;
  }
  if (!o.world_file.empty()) {
    if (!o.dem_files.empty() || !o.buildings_file.empty()) {
      out.error = "--world cannot be combined with --dem or --buildings";
      return out;
    }
    out.inputs.push_back(o.world_file);
    io::WorldReadResult r = io::load_world_file(o.world_file);
    if (!r.error.empty()) {
      out.error = r.error;
      return out;
    }
    if (!r.dem_paths.empty()) {
      // The world file refers to rasters: load them, relative to the world file's folder.
      std::vector<std::string> paths;
      for (const std::string& p : r.dem_paths)
        paths.push_back(fs::path(p).is_absolute() ? p : (fs::path(o.world_file).parent_path() / p).string());
      out.inputs.insert(out.inputs.end(), paths.begin(), paths.end());
      io::DemLoadResult dem = io::load_dem(paths, r.world->origin() ? r.world->origin() : origin);
      if (!dem.error.empty()) {
        out.error = fmt::format("{}: terrain.paths: {}", o.world_file, dem.error);
        return out;
      }
      world::World w(r.world->bounds(), dem.terrain(), r.world->buildings(),
                     dem.origin ? dem.origin : r.world->origin());
      if (std::string why = world::validate(w); !why.empty()) {
        out.error = fmt::format("{}: {}", o.world_file, why);
        return out;
      }
      out.world = std::move(w);
    } else {
      out.world = std::move(r.world);
    }
    out.generator = r.generator;
    if (o.dem_spacing_m > 0.0) {
      if (out.world->terrain().is_flat()) {
        out.error = fmt::format("--dem-spacing {:g}: {} has flat terrain, and the option applies only to a DEM",
                                o.dem_spacing_m, o.world_file);
        return out;
      }
      std::string why;
      out.planning = planning_world_over(*out.world, o.dem_spacing_m, out.notes, why);
      if (!out.planning) {
        out.error = fmt::format("--dem-spacing {:g} m: {}", o.dem_spacing_m, why);
        return out;
      }
    }
    return out;
  }
  if (!o.dem_files.empty() || !o.buildings_file.empty()) {
    out.inputs.insert(out.inputs.end(), o.dem_files.begin(), o.dem_files.end());
    if (!o.buildings_file.empty()) out.inputs.push_back(o.buildings_file);
    world::Terrain terrain = world::Terrain::flat();
    if (!o.dem_files.empty()) {
      io::DemLoadResult dem = io::load_dem(o.dem_files, origin);
      if (!dem.error.empty()) {
        out.error = dem.error;
        return out;
      }
      for (const std::string& w : dem.warnings) out.notes.push_back(w);
      terrain = dem.terrain();
      if (dem.origin) origin = dem.origin;
    }
    std::vector<world::Building> buildings;
    if (!o.buildings_file.empty()) {
      io::FootprintImportParams fp;
      fp.default_height_m = o.default_building_height_m;
      io::FootprintLoadResult f = io::load_footprints(o.buildings_file, origin, &terrain, fp);
      if (!f.error.empty()) {
        out.error = f.error;
        return out;
      }
      for (const std::string& w : f.warnings) out.notes.push_back(w);
      if (f.origin) origin = f.origin;
      buildings = std::move(f.buildings);
      if (buildings.empty() && terrain.is_flat()) {
        std::string why;
        for (std::size_t i = 0; i < std::min<std::size_t>(f.warnings.size(), 3); ++i)
          why += (i == 0 ? " (" : "; ") + f.warnings[i];
        out.error = fmt::format("{}: no building footprint could be read from it{}", o.buildings_file,
                                why.empty() ? why : why + ")");
        return out;
      }
    }
    // Bounds: the terrain's extent, else the footprints' with a margin of 200 m round them.
    world::WorldBounds bounds;
    double top = 0.0;
    for (const world::Building& b : buildings) top = std::max(top, b.top_alt_m);
    if (!terrain.is_flat()) {
      bounds.horizontal = terrain.extent();
      bounds.min_alt_m = terrain.min_height_in(bounds.horizontal);
      top = std::max(top, terrain.max_height_in(bounds.horizontal));
    } else {
      for (const world::Building& b : buildings) bounds.horizontal.extend(b.footprint.bounds());
      bounds.horizontal = bounds.horizontal.inflated(200.0);
      bounds.min_alt_m = 0.0;
    }
    bounds.max_alt_m = top + 300.0;
    world::World w(bounds, std::move(terrain), std::move(buildings), origin);
    if (std::string why = world::validate(w); !why.empty()) {
      std::string files;
      for (const std::string& f : out.inputs) files += (files.empty() ? "" : ", ") + f;
      out.error = fmt::format("the world read from {}: {}", files, why);
      return out;
    }
    if (o.dem_spacing_m > 0.0 && !w.terrain().is_flat()) {
      std::string why;
      std::optional<world::World> planning = planning_world_over(w, o.dem_spacing_m, out.notes, why);
      if (!planning) {
        out.error = fmt::format("--dem-spacing {:g} m: {}", o.dem_spacing_m, why);
        return out;
      }
      out.planning = std::move(planning);
    }
    out.world = std::move(w);
    return out;
  }
  if (o.dem_spacing_m != 0.0) {
    out.error = fmt::format("--dem-spacing {} applies only to a DEM (--dem, or a scenario's terrain rasters)", o.dem_spacing_m);
    return out;
  }
  if (std::string why = world::validate(o.city); !why.empty()) {
    out.error = "city: " + why;
    return out;
  }
  world::World city = world::generate_city(o.city);
  out.world = world::World(city.bounds(), city.terrain(), city.buildings(), origin ? origin : kDefaultOrigin);
  out.generator = o.city;
  return out;
}

}  // namespace mavoid::ground
