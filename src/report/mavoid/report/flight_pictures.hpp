#pragma once
// Pictures of a simulated flight (SVG): the ground track on the map and the altitude profile
// along the track. They read a sim::FlightResult, never throw, and leave NaN and infinity out.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/io/flight_records.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::report {

using geometry::Vec3;

struct GroundTrackOptions {
  double map_size_px = 1000.0;         // the map's longer side
  double margin_px = 40.0;
  std::string title;                   // first title line; the flight in numbers follows it
  bool number_waypoints = true;
  std::size_t max_terrain_cells = 200; // per side of the terrain raster
  std::size_t max_track_points = 5000; // the flown track is decimated to at most this many
  // Buildings whose roof plus clearance_m lies below this altitude are drawn pale and hatched,
  // as ones the aircraft may overfly (NaN: none).
  double flight_altitude_m = std::numeric_limits<double>::quiet_NaN();
  double clearance_m = 0.0;
  // The setup, for the third title line and the wind arrow (without it the wind arrow shows
  // the mean wind of the telemetry).
  std::optional<io::FlightInfo> info;
  // Pop-up obstacles: in the truth the aircraft flew through, not on the map that world is.
  // Drawn over the map's buildings in their own colour, and kept in view.
  std::vector<sim::PopupBox> popups;
  std::size_t max_laser_beams = 3000;  // beams and map/below returns drawn (every k-th shot beyond)
};

// North-up map in the look of render_plan_svg: terrain, buildings shaded by roof altitude,
// the planned waypoint legs (dashed, numbered waypoints), the planned kappa-trajectory
// (result.planned_trajectory), the flown ground track (solid, from telemetry), a red cross at
// the collision, a marker at the least clearance, the wind arrow, scale bar, north arrow,
// legend. world is the map; options.popups are drawn over it (class "popup").
// The reactive planner's record, when there is one:
// - result.laser: each beam a faint line from origin to end (class "laser-beam", decimated to
//   options.max_laser_beams), each return a dot by what the aircraft took it for (class
//   "laser-hit obstacle" red, "laser-hit known" grey, "laser-hit below" light blue; misses and
//   dropouts no dot). Every obstacle return is drawn, however many. Beams do not widen the map.
// - result.decisions other than resume: every triangle side weighed (class "avoid-side", with
//   "crossed" faint, "untrackable" dashed), the side flown bold (class "avoid-side chosen") with
//   its tracking point r (class "track-point"), and where the aircraft decided (class
//   "decision avoid|switch|untrackable|blocked", labelled "avoid 19.0 s"); resume decisions a
//   marker (class "decision resume"). With more than 20 decisions the sides weighed are drawn
//   for the first few only, the sides flown for all, and only those first few are labelled.
// - telemetry flown while avoiding: drawn over the track in the avoidance colour (class
//   "track-avoiding").
// Nothing of these is drawn when they are empty. Never throws.
std::string render_ground_track_svg(const world::World& world, const sim::FlightResult& result,
                                    const std::vector<Vec3>& waypoints, const GroundTrackOptions& options = {});

struct AltitudeProfileOptions {
  double width_px = 1200.0;
  double height_px = 560.0;
  std::string title;
  std::size_t max_points = 5000;       // samples drawn along the track
  std::optional<io::FlightInfo> info;
  // Pop-up obstacles (not on the map that world is): their roofs (terrain at the centre plus
  // height_m) count as buildings under the track, drawn in the pop-up colour.
  std::vector<sim::PopupBox> popups;
};

// Altitude against distance flown along the ground track: the flown altitude, the commanded
// altitude, the terrain under the aircraft (filled) and the roofs of the buildings under the
// track (the highest roof whose footprint holds the aircraft's horizontal position), the
// collision and the least clearance marked, with axes, ticks, legend and title. Pop-ups'
// roofs (options.popups) are drawn as class "popup-roof", and the stretches flown while
// avoiding (TelemetrySample::avoiding) shaded as class "avoiding". Never throws.
std::string render_altitude_profile_svg(const world::World& world, const sim::FlightResult& result,
                                        const std::vector<Vec3>& waypoints,
                                        const AltitudeProfileOptions& options = {});

}  // namespace mavoid::report
