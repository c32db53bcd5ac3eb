#include <gtest/gtest.h>

#include "test_temp_dir.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mavoid/fixtures/text.hpp"
#include "mavoid/fixtures/hand_made.hpp"
#include "mavoid/io/atomic_file.hpp"
#include "mavoid/io/path_export.hpp"
#include "mavoid/io/world_json.hpp"
#include "mavoid/planning/kappa.hpp"
#include "mavoid/world/city.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace mavoid;
using fixtures::count_of;
using geometry::Vec2;
using geometry::Vec3;

using io::testing::TempDir;
using fixtures::grid_world;
using fixtures::turning_plan;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void expect_same_world(const world::World& a, const world::World& b) {
  EXPECT_EQ(a.bounds().horizontal.min, b.bounds().horizontal.min);
  EXPECT_EQ(a.bounds().horizontal.max, b.bounds().horizontal.max);
  EXPECT_EQ(a.bounds().min_alt_m, b.bounds().min_alt_m);
  EXPECT_EQ(a.bounds().max_alt_m, b.bounds().max_alt_m);
  ASSERT_EQ(a.origin().has_value(), b.origin().has_value());
  if (a.origin()) {
    EXPECT_EQ(a.origin()->lat_deg, b.origin()->lat_deg);
    EXPECT_EQ(a.origin()->lon_deg, b.origin()->lon_deg);
    EXPECT_EQ(a.origin()->alt_m, b.origin()->alt_m);
  }
  ASSERT_EQ(a.terrain().is_flat(), b.terrain().is_flat());
  if (a.terrain().is_flat()) {
    EXPECT_EQ(a.terrain().flat_height_m(), b.terrain().flat_height_m());
  } else {
    const world::HeightGrid& g = a.terrain().grid();
    const world::HeightGrid& h = b.terrain().grid();
    EXPECT_EQ(g.north_of_row0_m, h.north_of_row0_m);
    EXPECT_EQ(g.east_of_col0_m, h.east_of_col0_m);
    EXPECT_EQ(g.spacing_north_m, h.spacing_north_m);
    EXPECT_EQ(g.spacing_east_m, h.spacing_east_m);
    EXPECT_EQ(g.rows, h.rows);
    EXPECT_EQ(g.cols, h.cols);
    EXPECT_EQ(g.heights_m, h.heights_m);
  }
  ASSERT_EQ(a.buildings().size(), b.buildings().size());
  for (std::size_t i = 0; i < a.buildings().size(); ++i) {
    const world::Building& x = a.buildings()[i];
    const world::Building& y = b.buildings()[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.base_alt_m, y.base_alt_m);
    EXPECT_EQ(x.top_alt_m, y.top_alt_m);
    ASSERT_EQ(x.footprint.size(), y.footprint.size());
    for (std::size_t k = 0; k < x.footprint.size(); ++k) EXPECT_EQ(x.footprint.vertices[k], y.footprint.vertices[k]);
  }
}

// The JSON of a valid world for the malformed-input cases to break.
json valid_world_json() {
  return json::parse(io::world_to_json(grid_world(), std::nullopt));
}

std::string read_error(const json& j) {
  const io::WorldReadResult r = io::read_world_json(j.dump(), "world.json");
  EXPECT_FALSE(r.ok());
  return r.error;
}

}  // namespace

// ------------------------------------------------------------------------------ world files

TEST(WorldJson, GeneratedCityRoundTripsExactly) {
  world::CityParams p;
  p.blocks_per_side = 5;
  p.built_fraction = 0.8;
  p.seed = 0xfeedface12345678ULL;  // above 2^53: must survive as an integer, not a double
  const world::World city = world::generate_city(p);
  const std::string text = io::world_to_json(city, p);
  const io::WorldReadResult r = io::read_world_json(text, "city.json");
  ASSERT_TRUE(r.ok()) << r.error;
  expect_same_world(city, *r.world);
  ASSERT_TRUE(r.generator.has_value());
  EXPECT_EQ(r.generator->seed, p.seed);
  EXPECT_EQ(r.generator->blocks_per_side, p.blocks_per_side);
  EXPECT_EQ(r.generator->built_fraction, p.built_fraction);
  EXPECT_EQ(r.generator->mean_height_m, p.mean_height_m);
  EXPECT_TRUE(r.dem_paths.empty());
  // Writing what was read gives the same text.
  EXPECT_EQ(io::world_to_json(*r.world, r.generator), text);
  // And the world regenerated from the recorded parameters is the one in the file.
  expect_same_world(world::generate_city(*r.generator), *r.world);
}

TEST(WorldJson, GridTerrainOriginAndLShapeRoundTrip) {
  const world::World w = grid_world();
  const std::string text = io::world_to_json(w, std::nullopt);
  const io::WorldReadResult r = io::read_world_json(text, "grid.json");
  ASSERT_TRUE(r.ok()) << r.error;
  expect_same_world(w, *r.world);
  EXPECT_FALSE(r.generator.has_value());
  EXPECT_EQ(r.world->buildings()[0].footprint.size(), 6u);
}

// A raster kept in its own grid keeps its placement through world.json: the same surface read back.
TEST(WorldJson, PlacedRasterTerrainRoundTrips) {
  world::HeightGrid g;
  g.rows = 6;
  g.cols = 7;
  g.spacing_north_m = g.spacing_east_m = 30.0;
  for (std::size_t i = 0; i < g.rows * g.cols; ++i) g.heights_m.push_back(static_cast<double>((i * 37) % 11) * 4.5);
  world::GridPlacement p;
  p.south_m = -200.0;
  p.west_m = -200.0;
  p.step_m = 100.0;
  p.rows = p.cols = 5;
  for (std::size_t r = 0; r < p.rows; ++r)
    for (std::size_t c = 0; c < p.cols; ++c) {
      const double n = p.south_m + 100.0 * static_cast<double>(r), e = p.west_m + 100.0 * static_cast<double>(c);
      // A grid turned 5 degrees and slightly bent.
      p.nodes.push_back({(e * 0.996 + n * 0.087 + 1e-4 * e * n) / 30.0 + 3.0, (-n * 0.996 + e * 0.087) / 30.0 + 2.5});
    }
  p.extent = geometry::Box2{{-60.0, -80.0}, {60.0, 80.0}};
  p.max_error_m = 4e-4;
  world::WorldBounds b;
  b.horizontal = p.extent;
  b.min_alt_m = 0.0;
  b.max_alt_m = 300.0;
  const world::World w(b, world::Terrain::from_raster(g, p), {}, world::GeoOrigin{46.5, 7.5, 500.0});
  const std::string text = io::world_to_json(w, std::nullopt);
  const io::WorldReadResult r = io::read_world_json(text, "placed.json");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_TRUE(r.world->terrain().placement().has_value());
  EXPECT_EQ(r.world->terrain().placement()->max_error_m, 4e-4);
  for (int k = 0; k < 200; ++k) {
    const Vec2 q(-60.0 + 120.0 * (k % 17) / 16.0, -80.0 + 160.0 * (k % 13) / 12.0);
    EXPECT_EQ(r.world->terrain().height_at(q), w.terrain().height_at(q));
  }
  EXPECT_EQ(io::world_to_json(*r.world, std::nullopt), text);
  // A placement with a node missing is refused, naming the field.
  json j = json::parse(text);
  j["terrain"]["placement"]["nodes_uv"].erase(0);
  const io::WorldReadResult bad = io::read_world_json(j.dump(), "placed.json");
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.error.find("terrain.placement.nodes_uv"), std::string::npos) << bad.error;
}

TEST(WorldJson, FileRoundTripThroughAtomicWrite) {
  TempDir dir;
  const fs::path file = dir.path() / "w.json";
  std::string error;
  ASSERT_TRUE(io::write_file_atomically(file.string(), io::world_to_json(grid_world(), std::nullopt), &error)) << error;
  const io::WorldReadResult r = io::load_world_file(file.string());
  ASSERT_TRUE(r.ok()) << r.error;
  expect_same_world(grid_world(), *r.world);

  const io::WorldReadResult missing = io::load_world_file((dir.path() / "nope.json").string());
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error.find("nope.json"), std::string::npos) << missing.error;
}

TEST(WorldJson, DemTerrainIsReportedNotLoaded) {
  json j = valid_world_json();
  j["terrain"] = {{"type", "dem"}, {"paths", {"tiles/a.tif", "/abs/b.tif"}}};
  const io::WorldReadResult r = io::read_world_json(j.dump(), "world.json");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.dem_paths, (std::vector<std::string>{"tiles/a.tif", "/abs/b.tif"}));
  EXPECT_TRUE(r.world->terrain().is_flat());

  TempDir dir;
  const fs::path file = dir.path() / "dem_world.json";
  ASSERT_TRUE(io::write_file_atomically(file.string(), j.dump(), nullptr));
  const io::WorldReadResult f = io::load_world_file(file.string());
  ASSERT_TRUE(f.ok()) << f.error;
  EXPECT_EQ(f.dem_paths[0], (dir.path() / "tiles/a.tif").string());
  EXPECT_EQ(f.dem_paths[1], "/abs/b.tif");

  j["terrain"]["paths"] = json::array();
  EXPECT_NE(read_error(j).find("terrain.paths: expected a non-empty array"), std::string::npos);
}

TEST(WorldJson, MalformedInputNamesFileAndField) {
  struct Case {
    const char* name;
    std::function<void(json&)> mutate;
    const char* expected;
  };
  const std::vector<Case> cases{
      {"vertex of wrong type", [](json& j) { j["buildings"][1]["footprint"][2][1] = "east"; },
       "world.json: buildings[1].footprint[2][1]: expected a finite number, got a string"},
      {"NaN written as null", [](json& j) { j["buildings"][0]["base_alt_m"] = std::nan(""); },
       "buildings[0].base_alt_m: expected a finite number, got null"},
      {"missing bound", [](json& j) { j["bounds"].erase("alt_max_m"); }, "bounds.alt_max_m: missing"},
      {"missing buildings", [](json& j) { j.erase("buildings"); }, "world.json: buildings: missing"},
      {"wrong type", [](json& j) { j["buildings"][0]["top_alt_m"] = "high"; },
       "buildings[0].top_alt_m: expected a finite number, got a string"},
      {"boolean is not a number", [](json& j) { j["bounds"]["north_min_m"] = true; },
       "bounds.north_min_m: expected a finite number, got a boolean"},
      {"negative spacing", [](json& j) { j["terrain"]["spacing_north_m"] = -5.0; },
       "terrain.spacing_north_m: -5 is out of range: allowed 0 to"},
      {"zero spacing", [](json& j) { j["terrain"]["spacing_east_m"] = 0.0; },
       "terrain.spacing_east_m: must be greater than 0"},
      {"negative rows", [](json& j) { j["terrain"]["rows"] = -4; }, "terrain.rows: -4 is out of range: allowed 2 to"},
      {"fractional cols", [](json& j) { j["terrain"]["cols"] = 6.5; }, "terrain.cols: expected a whole number"},
      {"height count", [](json& j) { j["terrain"]["heights_m"].erase(3); },
       "terrain.heights_m: has 27 values; rows * cols = 4 x 7 are needed"},
      {"bad height", [](json& j) { j["terrain"]["heights_m"][9] = nullptr; },
       "terrain.heights_m[9] (row 1, col 2): expected a finite number"},
      {"top below base", [](json& j) { j["buildings"][1]["top_alt_m"] = 10.0; },
       "buildings[1].top_alt_m: must be above base_alt_m (15), got 10"},
      {"top equal to base", [](json& j) { j["buildings"][1]["top_alt_m"] = 15.0; },
       "buildings[1].top_alt_m: must be above base_alt_m"},
      {"self-crossing footprint",
       [](json& j) { j["buildings"][0]["footprint"] = json::parse("[[0,0],[10,10],[10,0],[0,10]]"); },
       "buildings[0].footprint: edges cross each other"},
      {"two vertices", [](json& j) { j["buildings"][0]["footprint"] = json::parse("[[0,0],[10,10]]"); },
       "buildings[0].footprint: has 2 vertices; at least 3 are needed"},
      {"flat triangle", [](json& j) { j["buildings"][0]["footprint"] = json::parse("[[0,0],[10,10],[20,20]]"); },
       "buildings[0].footprint"},
      {"vertex with three numbers", [](json& j) { j["buildings"][0]["footprint"][1] = json::parse("[1,2,3]"); },
       "buildings[0].footprint[1]: expected a [north_m, east_m] pair, got an array of 3 values"},
      {"terrain short of bounds", [](json& j) { j["bounds"]["east_max_m"] = 250.0; },
       "world.json: terrain: the height grid covers"},
      {"empty bounds", [](json& j) { j["bounds"]["north_max_m"] = -100.0; },
       "bounds.north_max_m: must be greater than north_min_m (-100), got -100"},
      {"coordinate too large", [](json& j) { j["bounds"]["north_min_m"] = -1e300; },
       "bounds.north_min_m: -1e+300 is out of range"},
      {"latitude", [](json& j) { j["origin"]["lat_deg"] = 91.0; }, "origin.lat_deg: 91 is out of range: allowed -90 to 90"},
      {"unknown field", [](json& j) { j["buildings"][0]["hieght"] = 3; },
       "buildings[0].hieght: unknown field (allowed here: id, footprint, base_alt_m, top_alt_m)"},
      {"id of wrong type", [](json& j) { j["buildings"][0]["id"] = 7; }, "buildings[0].id: expected a string, got a number"},
      {"terrain type", [](json& j) { j["terrain"]["type"] = "lava"; }, "terrain.type: \"lava\" is not a terrain type"},
      {"format", [](json& j) { j["format"] = "geojson"; }, "format: expected \"mavoid-world\", got \"geojson\""},
      {"version", [](json& j) { j["version"] = 2; }, "version: 2 is not supported"},
      {"buildings not an array", [](json& j) { j["buildings"] = json::object(); }, "buildings: expected an array, got an object"},
      {"top level", [](json& j) { j = json::array(); }, "world.json: (top level): expected an object, got an array"},
      {"generator range", [](json& j) { j["generator"] = {{"type", "city"}, {"built_fraction", 2.0}}; },
       "generator: built_fraction = 2 is out of range"},
  };
  for (const Case& c : cases) {
    json j = valid_world_json();
    c.mutate(j);
    const std::string error = read_error(j);
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": got \"" << error << "\"";
  }
}

TEST(WorldJson, TextLevelErrors) {
  std::string text = valid_world_json().dump();
  // JSON has no NaN or infinity; nlohmann rejects a literal that overflows a double.
  const std::string key = "\"top_alt_m\":";
  text.replace(text.find(key) + key.size(), 5, "1e999");
  io::WorldReadResult r = io::read_world_json(text, "world.json");
  EXPECT_NE(r.error.find("world.json: not valid JSON: number overflow parsing '1e999'"), std::string::npos) << r.error;

  r = io::read_world_json("{\"format\": \"mavoid-world\",", "broken.json");
  EXPECT_NE(r.error.find("broken.json: not valid JSON: parse error at line 1"), std::string::npos) << r.error;
  r = io::read_world_json("", "empty.json");
  EXPECT_NE(r.error.find("empty.json: not valid JSON"), std::string::npos) << r.error;
  r = io::read_world_json("{\"format\": NaN}", "nan.json");
  EXPECT_NE(r.error.find("nan.json: not valid JSON"), std::string::npos) << r.error;
}

// A small in-test fuzzer: byte mutations of a valid file never throw or crash, and each
// failure says which file it is about.
TEST(WorldJson, MutatedInputNeverThrows) {
  const std::string base = io::world_to_json(grid_world(), std::nullopt);
  std::mt19937_64 rng(7);
  const std::string alphabet = "{}[]\",:-+.eE0123456789 nulltruefalse\\\x01\xff";
  int accepted = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[pos] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(pos, 1 + rng() % 8); break;
        default: text.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;
      }
      if (text.empty()) text = "{";
    }
    io::WorldReadResult r;
    ASSERT_NO_THROW(r = io::read_world_json(text, "fuzz.json"));
    if (r.ok()) {
      ++accepted;
      EXPECT_TRUE(world::validate(*r.world).empty());
    } else {
      EXPECT_EQ(r.error.rfind("fuzz.json: ", 0), 0u) << r.error;
    }
  }
  EXPECT_GT(accepted, 0);  // some edits (inside numbers, ids) keep the file valid
}

// ------------------------------------------------------------------------------ atomic write

TEST(AtomicFile, ReplacesContentAndLeavesNoTemporary) {
  TempDir dir;
  const fs::path file = dir.path() / "out.txt";
  std::string error;
  ASSERT_TRUE(io::write_file_atomically(file.string(), "first version, longer than the second\n", &error)) << error;
  EXPECT_EQ(read_text(file), "first version, longer than the second\n");
  ASSERT_TRUE(io::write_file_atomically(file.string(), "second\n", &error)) << error;
  EXPECT_EQ(read_text(file), "second\n");
  ASSERT_TRUE(io::write_file_atomically(file.string(), "", &error)) << error;
  EXPECT_EQ(read_text(file), "");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "out.txt");
  }
  EXPECT_EQ(entries, 1u);
}

TEST(AtomicFile, FailureReportsAndLeavesNothing) {
  TempDir dir;
  std::string error;
  const fs::path bad = dir.path() / "no-such-folder" / "out.txt";
  EXPECT_FALSE(io::write_file_atomically(bad.string(), "x", &error));
  EXPECT_NE(error.find("out.txt"), std::string::npos) << error;
  // Renaming over a folder fails after the temporary was written: it must be removed.
  const fs::path folder = dir.path() / "a-folder";
  fs::create_directories(folder / "inside");
  error.clear();
  EXPECT_FALSE(io::write_file_atomically(folder.string(), "x", &error));
  EXPECT_NE(error.find("rename"), std::string::npos) << error;
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// ------------------------------------------------------------------------------ path exports

namespace {

const world::GeoOrigin kProvo{40.2338, -111.6585, 1387.0};

}  // namespace

TEST(PathJson, HoldsResultParametersAndExtra) {
  const planning::PlanResult r = turning_plan();
  planning::PlannerParams p;
  p.flight.mode = planning::AltitudeMode::kConstantClimb;
  p.step_m = 25.0;
  const std::string text = io::path_json(r, p, json{{"seed", 17}, {"planning_time_s", 0.25}, {"status", "overridden"}});
  const json j = json::parse(text);
  EXPECT_EQ(j["status"], "overridden");  // extra wins
  ASSERT_EQ(j["waypoints"].size(), 4u);
  EXPECT_EQ(j["waypoints"][2]["east_m"], 400.0);
  EXPECT_EQ(j["waypoints"][3]["alt_m"], 90.0);
  EXPECT_EQ(j["raw_waypoints"].size(), 6u);
  EXPECT_EQ(j["parameters"]["mode"], "constant-climb");
  EXPECT_EQ(j["parameters"]["step_m"], 25.0);
  EXPECT_EQ(j["parameters"]["turn_radius_m"], 50.0);
  EXPECT_TRUE(j["parameters"].contains("max_descent_rad"));
  EXPECT_TRUE(j["parameters"].contains("max_iterations"));
  EXPECT_EQ(j["flight_used"]["altitude_m"], 80.0);
  EXPECT_EQ(j["tree_size"], 4);
  EXPECT_EQ(j["iterations"], 42);
  EXPECT_EQ(j["waypoints_before_smoothing"], 6);
  EXPECT_EQ(j["waypoints_after_smoothing"], 4);
  EXPECT_EQ(j["seed"], 17);
  EXPECT_DOUBLE_EQ(j["length_m"].get<double>(), r.length_m);

  planning::PlanResult failed;
  failed.length_m = std::nan("");
  const json f = json::parse(io::path_json(failed, p));
  EXPECT_EQ(f["status"], "no-path-within-budget");
  EXPECT_TRUE(f["length_m"].is_null());
}

TEST(QgcPlan, ItemsMatchWaypointsAndGeodesy) {
  const world::LocalFrame frame(kProvo);
  const planning::PlanResult r = turning_plan();
  std::vector<Vec3> wps = r.waypoints;
  wps.insert(wps.begin() + 1, geometry::ned_from(100, 0, 80));
  io::QgcPlanOptions o;
  o.firmware = io::QgcPlanOptions::Firmware::kArduPilot;
  const std::string text = io::qgc_plan_json(wps, frame, o);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const json j = json::parse(text);
  EXPECT_EQ(j["fileType"], "Plan");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["groundStation"], "QGroundControl");
  EXPECT_EQ(j["geoFence"]["version"], 2);
  EXPECT_EQ(j["rallyPoints"]["version"], 2);
  const json& m = j["mission"];
  EXPECT_EQ(m["version"], 2);
  EXPECT_EQ(m["firmwareType"], 3);
  EXPECT_EQ(m["vehicleType"], 1);
  ASSERT_EQ(m["items"].size(), wps.size());
  const json& first = m["items"][0];
  EXPECT_EQ(first["type"], "SimpleItem");
  EXPECT_EQ(first["command"], 16);
  EXPECT_EQ(first["frame"], 0);          // MAV_FRAME_GLOBAL: above mean sea level
  EXPECT_EQ(first["AltitudeMode"], 2);   // QGroundControl's "Absolute"
  EXPECT_EQ(m["globalPlanAltitudeMode"], 2);
  EXPECT_EQ(first["doJumpId"], 1);
  EXPECT_EQ(first["autoContinue"], true);
  EXPECT_TRUE(first["AMSLAltAboveTerrain"].is_null());
  ASSERT_EQ(first["params"].size(), 7u);
  EXPECT_TRUE(first["params"][3].is_null());
  EXPECT_NEAR(first["params"][4].get<double>(), kProvo.lat_deg, 1e-9);
  EXPECT_NEAR(first["params"][5].get<double>(), kProvo.lon_deg, 1e-9);
  // The origin's height above the sea plus the waypoint's local altitude, nothing else.
  EXPECT_NEAR(first["Altitude"].get<double>(), kProvo.alt_m + 80.0, 1e-6);
  EXPECT_NEAR(m["plannedHomePosition"][0].get<double>(), kProvo.lat_deg, 1e-9);
  EXPECT_NEAR(m["plannedHomePosition"][2].get<double>(), kProvo.alt_m, 1e-6);
  // 100 m north: 100 m / 111.0 km per degree at 40 deg latitude (WGS-84 meridian arc).
  const json& second = m["items"][1];
  EXPECT_NEAR(second["params"][4].get<double>() - kProvo.lat_deg, 0.0009, 0.00002);
  EXPECT_NEAR(second["params"][5].get<double>(), kProvo.lon_deg, 1e-9);
  EXPECT_EQ(second["doJumpId"], 2);
  // No tangent plane: 720 m away, a point 90 m up is 90 m above the origin's height.
  EXPECT_NEAR(m["items"][4]["Altitude"].get<double>(), kProvo.alt_m + 90.0, 1e-6);
  EXPECT_EQ(m["items"][4]["params"][6], m["items"][4]["Altitude"]);
}

// A constant-height mission: terrain-frame items at the planned height over the ground, and
// an AMSL copy whose straight legs keep the clearance over the same ground.
TEST(QgcPlan, ConstantHeightMissionsGoOutInTheTerrainFrameAndAsDenseAmslLegs) {
  const world::LocalFrame frame(kProvo);
  world::HeightGrid g;
  g.rows = g.cols = 21;
  g.spacing_north_m = g.spacing_east_m = 50.0;
  g.north_of_row0_m = 1000.0;
  for (std::size_t r = 0; r < g.rows; ++r)
    for (std::size_t c = 0; c < g.cols; ++c) g.heights_m.push_back(c == 10 ? 140.0 : 20.0 * std::sin(0.4 * static_cast<double>(r + c)));
  const world::Terrain t = world::Terrain::from_grid(g);
  planning::FlightConstraints flight;
  flight.mode = planning::AltitudeMode::kConstantHeight;
  flight.height_agl_m = 30.0;
  flight.clearance_m = 8.0;
  // Two waypoints on either side of the ridge along column 10, at 30 m over the ground.
  const std::vector<Vec3> wps = {Vec3(500.0, 100.0, -(t.height_at({500.0, 100.0}) + 30.0)),
                                 Vec3(520.0, 900.0, -(t.height_at({520.0, 900.0}) + 30.0))};
  const io::MissionFiles files = io::mission_files(wps, flight, t, frame);
  const json plan = json::parse(files.plan);
  const json& items = plan["mission"]["items"];
  ASSERT_EQ(items.size(), 2u);
  for (const json& item : items) {
    EXPECT_EQ(item["frame"], 10);
    EXPECT_EQ(item["AltitudeMode"], 4);
    EXPECT_NEAR(item["Altitude"].get<double>(), 30.0, 1e-9);
  }
  ASSERT_FALSE(files.plan_amsl.empty());
  EXPECT_GT(files.amsl_points_added, 0u);
  // Fly the AMSL legs straight, as an autopilot without terrain data does, over the terrain.
  const json amsl = json::parse(files.plan_amsl);
  std::vector<Vec3> legs;
  for (const json& item : amsl["mission"]["items"]) {
    EXPECT_EQ(item["frame"], 0);
    legs.push_back(frame.to_ned(item["params"][4].get<double>(), item["params"][5].get<double>(), item["Altitude"].get<double>()));
  }
  ASSERT_EQ(legs.size(), 2 + files.amsl_points_added);
  for (std::size_t i = 0; i + 1 < legs.size(); ++i)
    for (int k = 0; k <= 500; ++k) {
      const Vec3 q = legs[i] + (legs[i + 1] - legs[i]) * (k / 500.0);
      ASSERT_GE(geometry::altitude_of(q) - t.height_at(geometry::horizontal(q)), 8.0 - 1e-3) << i << " " << k;
    }
  // The planned waypoints alone, flown straight, would hit the ridge: the reason for the copy.
  EXPECT_FALSE(t.segment_clear(wps[0], wps[1], 0.0));
  // A constant-altitude mission needs no copy.
  flight.mode = planning::AltitudeMode::kConstantAltitude;
  EXPECT_TRUE(io::mission_files(wps, flight, t, frame).plan_amsl.empty());
}

TEST(Kml, LineStringAndPlacemarks) {
  const world::LocalFrame frame(kProvo);
  const planning::PlanResult r = turning_plan();
  io::KmlOptions o;
  o.name = "Provo <test> & co";
  const std::string kml = io::path_kml(r.waypoints, frame, o);
  EXPECT_EQ(kml.rfind("<?xml", 0), 0u);
  EXPECT_NE(kml.find("<kml xmlns=\"http://www.opengis.net/kml/2.2\">"), std::string::npos);
  EXPECT_EQ(count_of(kml, "<LineString>"), 1u);
  EXPECT_EQ(count_of(kml, "<Placemark>"), r.waypoints.size() + 1);
  EXPECT_EQ(count_of(kml, "<Placemark>"), count_of(kml, "</Placemark>"));
  EXPECT_NE(kml.find("Provo &lt;test&gt; &amp; co"), std::string::npos);
  const std::size_t a = kml.find("<coordinates>", kml.find("<LineString>"));
  const std::size_t b = kml.find("</coordinates>", a);
  std::istringstream coords(kml.substr(a + 13, b - a - 13));
  std::vector<std::string> tuples;
  for (std::string t; coords >> t;) tuples.push_back(t);
  ASSERT_EQ(tuples.size(), r.waypoints.size());
  double lon = 0, lat = 0, alt = 0;
  char c1 = 0, c2 = 0;
  std::istringstream(tuples[0]) >> lon >> c1 >> lat >> c2 >> alt;
  EXPECT_NEAR(lon, kProvo.lon_deg, 1e-8);
  EXPECT_NEAR(lat, kProvo.lat_deg, 1e-8);
  EXPECT_NEAR(alt, kProvo.alt_m + 80.0, 1e-3);
  EXPECT_NE(kml.find("<altitudeMode>absolute</altitudeMode>"), std::string::npos);

  o.altitude = io::KmlOptions::Altitude::kRelativeToGround;
  const world::World w = grid_world();
  o.terrain = &w.terrain();
  const std::string rel = io::path_kml(r.waypoints, frame, o);
  EXPECT_NE(rel.find("<altitudeMode>relativeToGround</altitudeMode>"), std::string::npos);
  const double ground = w.terrain().height_at({0, 0});
  EXPECT_NE(rel.find(fmt::format(",{:.3f}", 80.0 - ground)), std::string::npos);
}

TEST(PathJson, ReadsBackTheWaypointsAndTheFlightUsed) {
  planning::PlanResult r;
  r.status = planning::PlanStatus::kFound;
  r.waypoints = {geometry::ned_from(0, 0, 50), geometry::ned_from(300, 10, 55), geometry::ned_from(600, 400, 60)};
  r.flight.mode = planning::AltitudeMode::kConstantClimb;
  r.flight.turn_radius_m = 62.5;
  r.flight.kappa = 0.5;
  r.flight.start_heading_rad = 0.25;
  planning::PlannerParams params;
  const io::PathRead back = io::parse_path_json(io::path_json(r, params, {}), "p.json");
  ASSERT_TRUE(back.ok()) << back.error;
  ASSERT_EQ(back.waypoints.size(), 3u);
  EXPECT_NEAR((back.waypoints[1] - r.waypoints[1]).norm(), 0.0, 1e-9);
  EXPECT_EQ(back.flight.mode, planning::AltitudeMode::kConstantClimb);
  EXPECT_EQ(back.flight.turn_radius_m, 62.5);
  EXPECT_EQ(back.flight.kappa, 0.5);
  EXPECT_EQ(back.flight.start_heading_rad, 0.25);
}

TEST(PathJson, BadFilesNameTheField) {
  EXPECT_EQ(io::parse_path_json("[1]", "p.json").error.rfind("p.json: not a JSON object", 0), 0u);
  EXPECT_NE(io::parse_path_json(R"({"status": "no-path-within-budget", "waypoints": []})", "p.json").error.find("status"),
            std::string::npos);
  EXPECT_NE(io::parse_path_json(R"({"waypoints": [{"north_m": 0, "east_m": 0}]})", "p.json").error.find("waypoints[0].alt_m"),
            std::string::npos);
  EXPECT_NE(io::parse_path_json(R"({"waypoints": [{"north_m": 0, "east_m": 0, "alt_m": 1}]})", "p.json").error.find("at least 2"),
            std::string::npos);
  EXPECT_NE(io::parse_path_json(R"({"waypoints": [{"north_m": 0, "east_m": 0, "alt_m": 1}, {"north_m": 9, "east_m": 0, "alt_m": 1}],
             "flight_used": {"kappa": 3}})", "p.json").error.find("kappa"), std::string::npos);
  EXPECT_NE(io::read_path_json("/nonexistent/p.json").error.find("/nonexistent/p.json: no such file"), std::string::npos);
}

// What --waypoints refuses, path.json refuses too: nothing is taken that the option would not take.
TEST(PathJson, ValuesOutOfRangeOrOfTheWrongTypeAreRefusedNotIgnored) {
  const std::string two_legs_after = R"(, {"north_m": 900, "east_m": 0, "alt_m": 50}])";
  auto error_with = [&](const std::string& first, const std::string& rest = "") {
    return io::parse_path_json(R"({"waypoints": [)" + first + two_legs_after + rest + "}", "p.json").error;
  };
  EXPECT_NE(error_with(R"({"north_m": 1e300, "east_m": 0, "alt_m": 50})").find("waypoints[0]: north"), std::string::npos);
  EXPECT_NE(error_with(R"({"north_m": 0, "east_m": -1000001, "alt_m": 50})").find("at most 1e+06 m"), std::string::npos);
  EXPECT_NE(error_with(R"({"north_m": 0, "east_m": 0, "alt_m": -1e4})").find("altitude -10000 m is out of range"),
            std::string::npos);
  EXPECT_NE(error_with(R"({"north_m": 0, "east_m": 0, "alt_m": "50"})").find("waypoints[0].alt_m"), std::string::npos);
  const std::string ok = R"({"north_m": 0, "east_m": 0, "alt_m": 50})";
  EXPECT_EQ(error_with(ok), "");
  EXPECT_NE(error_with(ok, R"(, "flight_used": {"start_heading_rad": "north"})").find("start_heading_rad"),
            std::string::npos);
  EXPECT_NE(error_with(ok, R"(, "flight_used": {"turn_radius_m": "50"})").find("flight_used.turn_radius_m"),
            std::string::npos);
  EXPECT_EQ(error_with(ok, R"(, "flight_used": {"start_heading_rad": null})"), "");
  EXPECT_NE(error_with(ok, R"(, "origin": {"lat_deg": 200, "lon_deg": 0})").find("origin: expected lat_deg"),
            std::string::npos);
  EXPECT_EQ(error_with(ok, R"(, "origin": {"lat_deg": 40.2, "lon_deg": -111.6, "alt_m": 1400})"), "");
}

