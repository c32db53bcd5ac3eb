#pragma once
// The reactive planner in the loop (paper §IV): the aircraft's laser scan, its memory of what
// the beam found, and the avoidance decision of §IV.B, turned into a path for the path manager.
// It is the autopilot's: it sees the navigation estimate and the laser's ranges, never the
// simulator. Our reading of what the paper leaves open (docs/reactive.md, "In the loop"):
//  - A return that the a priori map explains (within map_tolerance_m plus map_tolerance_per_m
//    times its range of a mapped building or of the terrain) is a known obstacle, already
//    planned round: it is stored as a free beam up to the return, not as an obstacle point.
//    So is one more than below_margin_m below the commanded altitude: the aircraft passes over
//    it.
//  - On every fresh return, while tracking the mission: if a stored obstacle point ahead (along
//    the mission path's direction) lies within triangle_width/2 of the mission's path ahead, the six steps run with psi_d the
//    course the path follower commands toward the mission path, and the chosen side is flown.
//  - While avoiding, psi_d is held at its value when the avoidance began (so the triangles do not
//    turn as the aircraft leaves the path), and each return re-runs the steps: the aircraft keeps
//    to its side while no newly seen triangle crosses it (or its continuation), and then moves
//    to the best side of the same sign; to the other sign only when every side of this one is
//    crossed (turning back across the obstacle's front is what collides).
//  - The side is flown by a second PathManager: apex, base corner, then on along psi_d. The
//    mission is resumed once no obstacle point within triangle_width/2 of its path is ahead of
//    the aircraft less resume_margin_m (triangle_width/2 by default: the unseen depth of an
//    obstacle is taken to be like its width).
//  - Of the sides step 4 keeps, the one flown is ranked: first clear of the map's buildings by
//    map_clearance_m (the way to the tracking point, the side, and triangle_width +
//    resume_margin_m beyond its end, at the commanded altitude:
//    the paper's planner knows no map, ours does not steer into a known building); then
//    trackable in time (step 5); then with its continuation along psi_d clear of the other
//    triangles; then the cheapest (step 6).
//  - When no side can be tracked in time (step 5 drops them all), the cheapest uncrossed side is
//    flown anyway and the decision says so: steering away late beats flying on into the obstacle.
//  - Replanning in flight (beyond the paper; Replanner): with the mission's waypoints given to
//    decide(), the aircraft replans from where it is round the obstacles found, and flies the new
//    mission instead of the triangles, (a) at once when a fresh obstacle return within the laser's
//    range lies on the mission's path where neither triangle side round it is clear of the map
//    (a street narrower than the triangles), (b) when the six steps leave no side that is
//    both clear of the map and trackable in time, and (c) when the obstacles are passed but the
//    way back to the mission path (the follower turns straight for it) crosses a mapped
//    building. Only when no replan is found is the side flown (or the mission resumed).
//  - The last resort (beyond the paper): when the side left to fly runs into the map's
//    buildings and no replan was found, the aircraft does not fly it into the wall. It turns
//    onto the longest free way instead: of arcs at the turn radius through -150 ... 150 deg
//    then straight on, and full circles either side, the one that runs furthest clear of the
//    map (by map_clearance_m) and of every stored point (by triangle_width/2), an orbit first
//    when one fits over clear ground. It keeps replanning (retry_failed_s) on the way, takes
//    the first replan found, resumes once nothing lies on the mission ahead, and turns onto a
//    new free way when the one flown has less than two turn radii clear ahead. The decision
//    (kEscape) records the turn, the free run and whether it is an orbit. With no free way
//    either, the mission itself is kept while it passes every stored point by more than
//    map_clearance_m + 2 m (it was planned clear of the map; a side is not), the replan tried
//    again at each return; only a point nearer than that gets the least bad side. Before a free
//    way, a climb over the map's buildings (whose roofs are known) onto a side clear of them,
//    when it fits before the first building (climb_angle_rad); held until the aircraft is back
//    on the mission with its way clear at the mission's altitude (kClimb). A pop-up's top is
//    unknown (the scans aim along the flight path, never above it): where the first-sight
//    replan or the last resort finds no way, every other shot goes to an elevation probe over
//    the mission path where it passes the points found (a column: the beam over the point and
//    the obstacle's unseen depth behind it, map_clearance_m under the highest altitude the climb
//    reaches before it; three clear beams cap the top, a dropout reading as one), and when every
//    point near the path is so capped within reach, the mission is flown on over them at the cap
//    plus map_clearance_m (kClimb, climb_over), held until the columns are the probe's depth
//    behind. Past the obstacles, a way back to the mission through the map's buildings is not
//    taken while the path flown runs free (docs/reactive.md, "The last resort").
// Aircraft code: all storage is sized at construction; decide() allocates nothing and throws
// nothing.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <limits>
#include <optional>
#include <vector>

#include "mavoid/reactive/avoidance.hpp"
#include "mavoid/reactive/point_memory.hpp"
#include "mavoid/reactive/scan_scheduler.hpp"
#include "mavoid/flight/path_manager.hpp"
#include "mavoid/flight/replanner.hpp"
#include "mavoid/vehicle/readings.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::flight {

using vehicle::LaserReturn;
using vehicle::SensorReadings;

struct ReactiveParams {
  reactive::ScanParams scan;             // its triangle_width_m is set from avoidance's
  // triangle_length_m, triangle_width_m (Fig. 10's 90 m and 35 m) and r_t; in a simulation an
  // r_t of 0 takes the mission's turn radius (sim::SimParams).
  reactive::AvoidanceParams avoidance{90.0, 35.0, 0.0};
  std::size_t point_capacity = 256;      // laser points remembered
  bool avoid = true;                     // false: scan and remember, but never leave the mission
  // A return within map_tolerance_m plus map_tolerance_per_m times its range of the a priori
  // map is a known obstacle. The fixed part is for the position estimate: the GPS error drifts
  // (Beard and McLain's Gauss-Markov model, about 2 m a axis after 100 s), and moves every return
  // alike, near or far; the part per metre is for the attitude's (0.2 degrees in the simulated
  // AHRS, 0.0035 per metre). Measured (docs/reactive.md, "Known obstacles"): returns from the
  // map lay up to 4.7 m off it at every range. With 3 m and 0.02 instead, near returns from mapped
  // walls were taken for new obstacles and far pop-ups beside a wall for the wall.
  double map_tolerance_m = 5.0;
  double map_tolerance_per_m = 0.005;
  double below_margin_m = 10.0;          // a return this far below the commanded altitude is flown over
  double resume_margin_m = -1.0;         // negative: triangle_width / 2
  // A side is clear of the map when it keeps this far from its buildings (negative: the
  // mission's clearance, given by Autopilot::enable_reactive; else 5 m, the planner's default).
  double map_clearance_m = -1.0;
  // The last resort (see above); false: the least bad side is flown, as the paper would.
  bool escape = true;
  // The last resort's climb over the map's buildings: the steepest climb the aircraft is counted
  // on for, rad (negative: none is known, no climb; the simulation gives the airframe's), the
  // most it climbs above the commanded altitude, and the steps tried.
  double climb_angle_rad = -1.0;
  double max_climb_m = 60.0;
  double climb_step_m = 5.0;
  // The elevation probe and the climb over a pop-up whose top it found within reach (above;
  // docs/reactive.md, "The last resort"); false: only the map's buildings are climbed over.
  bool climb_over_popups = true;
  // How far behind an obstacle point a probe must pass clear (its unseen depth), m; negative:
  // triangle_width. The climb is held until the points are this far behind.
  double probe_depth_m = -1.0;
  std::size_t probe_columns = 32;        // columns probed, remembered (the one furthest behind gives way)
  // Replanning in flight; its prisms default to half_width triangle_width/2 + 1 m less the
  // mission's clearance (at least 2 m) and depth resume_margin_m, so a path planned round a
  // point keeps it beyond the threat band of triangle_width/2.
  ReplanParams replan;
};

std::string validate(const ReactiveParams& p);

// What the aircraft made of one laser return.
enum class ReturnKind { kMiss, kObstacle, kKnown, kBelow };
const char* to_string(ReturnKind kind);

// A decision that changed what the aircraft flies, or found it could not be changed for the better.
struct ReactiveDecision {
  enum class Kind {
    kAvoid,         // an obstacle on the mission path: a side chosen, avoidance begins
    kSwitch,        // while avoiding: another side chosen
    kResume,        // the obstacles are behind: back to the mission
    kUntrackable,   // avoidance begins on a side that cannot be tracked in time (step 5): none
                    // could, or the ones that could run into mapped buildings
    kBlocked,       // no side could be flown: every side crossed (cannot happen with the paper's
                    // triangles; kept honest) or none loads as a path
    kReplan,        // a new mission planned round the obstacles found (Replanner), flown instead
    kEscape,        // the last resort: no side clear of the map and no replan; the longest free way
    kClimb,         // the last resort: a side clear of the map's buildings once climbed over them
  } kind = Kind::kAvoid;
  // Why a replan was run: a street no triangle side can pass (street), no side both clear of
  // the map and trackable (no_side), or, the obstacles passed, a way back to the mission that
  // crosses the map's buildings (rejoin); what it found (when tried).
  enum class ReplanCause { kNone, kStreet, kNoSide, kRejoin } replan_cause = ReplanCause::kNone;
  bool replan_tried = false;
  ReplanResult::Status replan_status = ReplanResult::Status::kNoPath;
  std::size_t replan_iterations = 0;
  bool replan_deep = false;           // the replan's deeper second pass ran
  double t_s = 0.0;
  Vec2 position_ne_m{Vec2::Zero()};
  double course_rad = 0.0;
  double psi_d_rad = 0.0;
  std::size_t points_considered = 0;  // after step 2
  bool has_side = false;
  reactive::AvoidanceSide side;       // the side now flown (when has_side)
  // The side flown keeps map_clearance_m from the map's buildings (map_clear()); false when
  // none did and no replan was found (or none could be run yet): the least bad side.
  bool side_map_clear = true;
  // kEscape: the turn onto the free way (signed, positive right), how far it runs clear
  // (infinite for an orbit), and whether it is one.
  double escape_turn_rad = 0.0;
  double escape_free_m = 0.0;
  bool escape_orbit = false;
  // kClimb: the altitude climbed to (held until the way back to the mission is clear at its own).
  double climb_altitude_m = std::numeric_limits<double>::quiet_NaN();
  // kClimb over a pop-up on the mission path (not over the map's buildings onto a side), and the
  // highest top the elevation probe found below it there.
  bool climb_over = false;
  double probed_top_m = std::numeric_limits<double>::quiet_NaN();
};
const char* to_string(ReactiveDecision::Kind kind);
const char* to_string(ReactiveDecision::ReplanCause cause);

class ReactiveGuidance {
 public:
  // map: the a priori world the mission was planned in (may be null: every return is new).
  ReactiveGuidance(const ReactiveParams& params, std::uint64_t seed, const world::World* map);

  // Where to point the beam next (§IV.A). mission: the mission flown (may be null, or finished),
  // whose current piece's side of an obstacle the dimension scan favours, and along which (or
  // along the avoidance path, while avoiding) the trajectory scan looks ahead.
  reactive::ScanAim aim(const reactive::AircraftPose& pose, const PathManager* mission);
  // Stores a fresh return and says what it was.
  ReturnKind record(const reactive::AircraftPose& pose, const LaserReturn& laser, double altitude_cmd_m);
  // One decision after a fresh return. psi_d_rad: the course the follower commands toward the
  // mission's current piece. Returns true when it made a ReactiveDecision (last_decision()).
  // altitude_m: the commanded altitude, at which sides are checked against the map.
  // plan: the mission's waypoints, the one flown towards and its constraints, for replanning in
  // flight (null: the triangles only). Its position and course are the pose's.
  bool decide(const reactive::AircraftPose& pose, double course_rad, double psi_d_rad, const PathManager& mission,
              double altitude_m, double t_s, const ReplanRequest* plan = nullptr);
  // After a kReplan decision: the new mission, once (the caller loads it); null otherwise.
  const std::vector<Vec3>* take_new_mission();
  // The last replan run, found or not (its prisms and waypoints).
  [[nodiscard]] const ReplanResult& last_replan() const { return replan_; }
  [[nodiscard]] std::uint32_t replans_run() const { return replans_run_; }
  // Advances the avoidance path's pieces (half-plane switching), while avoiding.
  void advance(const Vec2& position_ne_m, double lead_m);

  [[nodiscard]] bool avoiding() const { return avoiding_; }
  // The path flown round an obstacle is given up (the flight computer left the mission it was
  // round: a new mission, a circle); the points stay, and the next return is judged afresh.
  void drop_avoidance() {
    avoiding_ = false;
    escaping_ = false;
    end_climb();
    stop_probing();
  }
  [[nodiscard]] bool escaping() const { return escaping_; }
  // The altitude of the last resort's climb while it is held (the autopilot flies the higher of
  // it and the mission's); NaN otherwise.
  [[nodiscard]] double climb_altitude_m() const { return climb_altitude_m_; }
  [[nodiscard]] const PathManager& avoidance_path() const { return avoidance_path_; }
  [[nodiscard]] const ReactiveDecision& last_decision() const { return decision_; }
  [[nodiscard]] std::uint32_t decision_count() const { return decisions_; }
  // The last planner run: the obstacle points it was given (horizontal) and its sides.
  [[nodiscard]] const std::vector<Vec2>& points() const { return points_; }
  [[nodiscard]] const std::vector<reactive::AvoidanceSide>& sides() const { return planner_.sides(); }
  [[nodiscard]] const reactive::PointMemory& memory() const { return memory_; }
  // The hits kept for the replanner past the memory's forgetting (ReplanParams::kept_hits;
  // empty when that is 0).
  [[nodiscard]] const reactive::PointMemory& kept_hits() const { return kept_hits_; }
  [[nodiscard]] const ReactiveParams& params() const { return p_; }
  // A column over the mission path where it passes an obstacle point, that the elevation probe
  // looked at: the obstacle's top
  // there is no higher than top_below_m() once clears reaches kProbeClears: a laser dropout reads
  // as a clear beam, so the top is taken to be under the highest of the kProbeClears lowest
  // clear beams (fooled only when all of them are dropouts: 8e-6 of columns at the default
  // laser's 2 %); too_high: a probe met it below the beam.
  struct ProbeColumn {
    Vec2 position_ne_m{Vec2::Zero()};
    std::array<double, 3> lowest_clear_m{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                         std::numeric_limits<double>::infinity()};
    int clears = 0;
    bool too_high = false;
    double t_s = 0.0;
    [[nodiscard]] double top_below_m() const { return lowest_clear_m.back(); }
  };
  static constexpr int kProbeClears = 3;
  static_assert(std::tuple_size_v<decltype(ProbeColumn::lowest_clear_m)> == kProbeClears);
  [[nodiscard]] const std::vector<ProbeColumn>& probe_columns() const { return columns_; }
  [[nodiscard]] bool probing() const { return probing_; }
  // The climb over a pop-up held (NaN: none).
  [[nodiscard]] double climb_over_altitude_m() const { return over_altitude_m_; }

 private:
  void end_climb() {
    climb_altitude_m_ = std::numeric_limits<double>::quiet_NaN();
    over_altitude_m_ = std::numeric_limits<double>::quiet_NaN();
  }
  // The clearance the mission kept, and the probe's columns, keep from points beside the path.
  [[nodiscard]] double kept_clear_m() const { return p_.map_clearance_m + 2.0; }
  // A climb's ceiling: mission_ceiling_m (the mission's altitude plus max_climb_m), within the
  // world's ceiling less the clearance.
  [[nodiscard]] double climb_ceiling_m(double mission_ceiling_m) const {
    return std::min(mission_ceiling_m, map_->bounds().max_alt_m - p_.map_clearance_m);
  }
  [[nodiscard]] bool climbs_over() const { return p_.climb_over_popups && p_.escape && map_ && p_.climb_angle_rad > 0.0; }
  // The probing ends with what it learnt (a new episode, a new mission, starts afresh).
  void stop_probing() {
    probing_ = false;
    columns_.clear();
  }
  // The column within kColumnAlongM of q along the path's direction there (the newest), or
  // columns_.size().
  [[nodiscard]] std::size_t column_at(const Vec2& q, const Vec2& along) const;
  // The stored hits within map_clearance_m + 2 m of the mission path, from behind_m behind the
  // aircraft to the laser's range: how many, whether every one lies in a column probed clear,
  // the altitude that clears the highest by map_clearance_m, and whether the climb to it fits
  // before each (at climb_angle_rad, after lag_s of flight; tolerance_m short of it allowed).
  struct OverPath {
    std::size_t points = 0;
    std::size_t columns = 0;  // columns probed clear there (needed_m and the reach are theirs)
    bool all_capped = true;
    bool too_high = false;    // a point's column was met under the probe's beam
    double nearest_uncapped_m = std::numeric_limits<double>::infinity();  // ... of the points not capped
    bool in_reach = true;
    double needed_m = -std::numeric_limits<double>::infinity();
    double top_m = -std::numeric_limits<double>::infinity();
  };
  [[nodiscard]] OverPath over_path(const reactive::AircraftPose& pose, const PathManager& mission, double lag_s,
                                   double behind_m, double tolerance_m) const;
  // The elevation probe's next shot, when one is due (every other shot while probing_): above the
  // nearest point on the mission path whose column is not settled. False: none.
  bool probe_aim(const reactive::AircraftPose& pose, const PathManager& mission, reactive::ScanAim* aim);
  // What the probe's return says of its column.
  void probe_result(const reactive::AircraftPose& pose, const LaserReturn& laser);
  // The climb over a pop-up: taken when every point near the mission path ahead is capped
  // within reach and under ceiling_m; held, raised or given up at each return.
  bool take_climb_over(const reactive::AircraftPose& pose, double course_rad, const PathManager& mission,
                       double ceiling_m, double t_s);
  // True while the held climb over goes on (the mission flown on, nothing else decided).
  bool hold_climb_over(const reactive::AircraftPose& pose, const PathManager& mission, double ceiling_m);
  void gather();
  // Keeps a hit for the replanner unless one kept lies within kept_hit_spacing_m. No allocation.
  void keep_for_replan(const reactive::ScanPoint& point);
  // An obstacle point within triangle_width/2 of the mission's path, not more than behind_m
  // behind the aircraft along ahead, within 1.25 triangle_length (step 2's reach).
  [[nodiscard]] bool threat_ahead(const Vec2& position, const Vec2& ahead, const PathManager& mission,
                                  double behind_m) const;
  // No stored obstacle point within map_clearance_m + 2 m of the mission's path ahead (within
  // 1.25 triangle_length).
  [[nodiscard]] bool mission_clear_of_points(const Vec2& position, const PathManager& mission) const;
  bool fly_side(const reactive::AvoidanceSide& side);
  // Of the last run's sides not crossed, of this sign (0: either): the best ranked (see choose()).
  [[nodiscard]] const reactive::AvoidanceSide* choose(int sign, const Vec2& position, double altitude_m) const;
  [[nodiscard]] bool map_clear(const reactive::AvoidanceSide& side, const Vec2& position, double altitude_m) const;
  // Past the side's end by triangle_width + resume_margin_m along the last run's psi_d: as far
  // as map_clear() looks.
  [[nodiscard]] Vec2 past_end(const reactive::AvoidanceSide& side) const;
  [[nodiscard]] bool continuation_clear(const reactive::AvoidanceSide& side) const;
  [[nodiscard]] Vec2 point_of(const reactive::AvoidanceSide& side) const;
  // Neither triangle side round the obstacle point q, laid along the line of sight from the
  // aircraft, is clear of the map's buildings: a street narrower than the triangles.
  [[nodiscard]] bool street_blocked(const Vec2& position, const Vec2& q, double altitude_m) const;
  // A mapped building within triangle_width of the point, its roof above the altitude less
  // map_clearance_m: a street's obstacle.
  [[nodiscard]] bool among_buildings(const Vec2& q, double altitude_m) const;
  // The way back from the position to the mission path: to its point rejoin_reach_m on from
  // the position's place on it, clear of the map's buildings by map_clearance_m.
  // When the course is given, the turn at the turn radius onto the tangent to that point is
  // checked as well.
  [[nodiscard]] bool rejoin_clear(const Vec2& position, const PathManager& mission, double altitude_m,
                                  double course_rad = std::numeric_limits<double>::quiet_NaN()) const;
  // Clear of the map's buildings by map_clearance_m and of the stored points by
  // triangle_width/2, at the commanded altitude.
  [[nodiscard]] bool free_at(const Vec2& q, double altitude_m) const;
  // The longest free way from the pose (see above): its turn, free run, orbit or not; false
  // when none runs clear even a turn radius.
  struct FreeWay {
    double turn_rad = 0.0;
    double free_m = 0.0;
    bool orbit = false;
  };
  // Sets the margins free_at() keeps: map_clearance_m and triangle_width/2, or what the
  // aircraft has now where it has less.
  void set_free_margins(const Vec2& position, double altitude_m);
  // (It sets the margins free_at() keeps.)
  [[nodiscard]] FreeWay longest_free_way(const Vec2& position, double course_rad, double altitude_m);
  // The last resort taken, when a free way runs at least at_least_m (a turn radius, or less
  // when the way flown now runs out sooner); the decision then.
  bool escape(const reactive::AircraftPose& pose, double course_rad, double altitude_m, double t_s,
              std::size_t considered, double at_least_m);
  // Within a few metres of the mission's path (or past its end).
  [[nodiscard]] bool on_mission(const Vec2& position, const PathManager& mission) const;
  // The last resort's climb: the lowest altitude, within max_climb_m and reach (climb_angle_rad
  // over the way before the first building at the present altitude), at which a side not
  // crossed (of this sign first, then either) is clear of the map; flown, and the decision then.
  // highest_m: the mission's altitude plus max_climb_m (climbs do not stack beyond it).
  bool climb(const reactive::AircraftPose& pose, double course_rad, double altitude_m, double highest_m, double t_s,
             int sign, const PathManager& mission, std::size_t considered);
  // The altitude returns and ways are judged at: the command, or while a climb is held the
  // altitude climbed to so far (never above the climb's).
  [[nodiscard]] double judged_altitude_m(const reactive::AircraftPose& pose, double altitude_cmd_m) const;
  // Starts decision_ (its kind, the pose, the replan tried in this decide()) and counts it.
  void open_decision(ReactiveDecision::Kind kind, const Vec2& position, double course_rad, double t_s,
                     std::size_t considered);
  // Loads that way as the avoidance path (escaping_); false when it cannot be loaded.
  bool fly_free_way(const Vec2& position, double course_rad, const FreeWay& way);
  // How far the avoidance path runs clear ahead of the position, up to horizon_m.
  [[nodiscard]] double free_ahead_m(const Vec2& position, double altitude_m, double horizon_m) const;
  bool try_replan(const reactive::AircraftPose& pose, double course_rad, double altitude_m, double t_s,
                  const ReplanRequest& plan, const PathManager& mission, ReactiveDecision::ReplanCause cause);
  ReactiveParams p_;
  const world::World* map_;
  reactive::ScanScheduler scheduler_;
  reactive::PointMemory memory_;
  reactive::PointMemory kept_hits_;  // for the replanner (ReplanParams::kept_hits)
  reactive::AvoidancePlanner planner_;
  PathManager avoidance_path_;
  PathManager spare_path_;           // a side is loaded here, then swapped in
  std::vector<Vec3> avoidance_waypoints_;
  std::vector<Vec2> points_;
  std::vector<Vec2> path_ahead_;     // the trajectory scan's points on the path followed
  bool avoiding_ = false;
  bool escaping_ = false;            // avoiding on a free way (the last resort), not a side
  double escape_map_margin_m_ = 0.0, escape_point_margin_m_ = 0.0;  // what free_at() keeps
  double held_psi_d_rad_ = 0.0;
  double planner_psi_d_rad_ = 0.0;   // the last planner run's
  reactive::AvoidanceSide flown_;
  Vec2 flown_point_{Vec2::Zero()};   // the obstacle point whose triangle the flown side belongs to
  Vec2 beyond_{Vec2::Zero()};        // where the avoidance path ends, on along psi_d
  bool blocked_said_ = false;
  std::optional<Replanner> replanner_;
  PathManager spare_mission_;        // a replanned mission is loaded here first, to be sure it flies
  ReplanResult replan_;
  ReactiveDecision::ReplanCause replan_cause_ = ReactiveDecision::ReplanCause::kNone;
  bool replan_tried_ = false;        // in this decide(): a replan was run
  bool new_mission_ = false;
  double next_replan_t_s_ = -std::numeric_limits<double>::infinity();
  double next_deep_replan_t_s_ = -std::numeric_limits<double>::infinity();  // ReplanParams::deep_retry_failed_s
  std::uint32_t replans_run_ = 0;
  double climb_altitude_m_ = std::numeric_limits<double>::quiet_NaN();  // the climb held (NaN: none)
  double over_altitude_m_ = std::numeric_limits<double>::quiet_NaN();   // ... when it is over a pop-up
  double probe_depth_m_ = 0.0;
  double mission_altitude_m_ = std::numeric_limits<double>::quiet_NaN();  // the last decide()'s command
  std::vector<ProbeColumn> columns_;  // reserved at construction (probe_columns)
  struct PendingProbe {
    bool valid = false;
    std::size_t column = 0;
    Vec2 point{Vec2::Zero()};        // the obstacle point probed above
  } pending_probe_;
  bool probing_ = false;             // the first-sight replan or the last resort found no way
  bool probe_turn_ = false;
  bool fresh_hit_ = false;           // the last return was an obstacle point
  Vec2 last_hit_{Vec2::Zero()};
  ReactiveDecision decision_;
  std::uint32_t decisions_ = 0;
};

}  // namespace mavoid::flight
