#include "mavoid/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mavoid/aircraft/rigid_body.hpp"
#include "mavoid/tuning/gains.hpp"

namespace mavoid::sim {

namespace {
// The share of the airframe's steadiest climb the reactive planner's last resort counts on.
constexpr double kClimbShare = 0.6;
// Independent random streams drawn from the experiment seed (geometry::derive_seed).
constexpr std::uint64_t kWindStream = 1;
constexpr std::uint64_t kSensorStream = 2;
constexpr std::uint64_t kLaserStream = 3;
constexpr std::uint64_t kScanStream = 4;

std::string describe(const world::World& world, const world::Obstruction& o) {
  if (o.kind == world::Obstruction::Kind::kTerrain) return "terrain";
  if (o.kind == world::Obstruction::Kind::kOutOfBounds) return "map edge";
  const auto& b = world.buildings()[o.building_index];
  return fmt::format("building {} (roof {:.1f} m)", b.id.empty() ? std::to_string(o.building_index) : b.id,
                     b.top_alt_m);
}
}  // namespace

const char* to_string(EventKind kind) {
  switch (kind) {
    case EventKind::kStart: return "start";
    case EventKind::kWaypointSwitch: return "waypoint";
    case EventKind::kPieceSwitch: return "piece";
    case EventKind::kCollision: return "collision";
    case EventKind::kFinished: return "finished";
    case EventKind::kTimeout: return "timeout";
    case EventKind::kLaserShot: return "laser";
    case EventKind::kAvoidance: return "avoidance";
    case EventKind::kStall: return "stall";
    case EventKind::kSaturation: return "saturation";
    case EventKind::kAltitudeError: return "altitude_error";
  }
  return "?";
}

const char* to_string(SimStatus status) {
  switch (status) {
    case SimStatus::kOk: return "ok";
    case SimStatus::kBadInput: return "bad-input";
    case SimStatus::kTrimFailed: return "trim-failed";
  }
  return "?";
}

std::string validate(const SimParams& p) {
  if (!(std::isfinite(p.dt_s) && p.dt_s > 0.0 && p.dt_s <= 0.1))
    return fmt::format("sim.dt_s = {} is out of range (0, 0.1]", p.dt_s);
  if (!(std::isfinite(p.max_time_s) && p.max_time_s >= 0.0 && p.max_time_s <= 1e6))
    return fmt::format("sim.max_time_s = {} is out of range [0, 1e6]", p.max_time_s);
  for (const auto& [name, bound] : {std::pair{"cross_track_m", p.tracking.cross_track_m},
                                    std::pair{"altitude_m", p.tracking.altitude_m}})
    if (bound && !(*bound > 0.0 && *bound <= 1000.0))
      return fmt::format("sim.tracking.{} = {} is out of range (0, 1000]", name, *bound);
  if (!(p.tracking.airspeed_fraction > 0.0 && p.tracking.airspeed_fraction <= 1.0))
    return fmt::format("sim.tracking.airspeed_fraction = {} is out of range (0, 1]", p.tracking.airspeed_fraction);
  if (!(std::isfinite(p.telemetry_period_s) && p.telemetry_period_s >= 0.0 && p.telemetry_period_s <= 60.0))
    return fmt::format("sim.telemetry_period_s = {} is out of range [0, 60]", p.telemetry_period_s);
  if (!(std::isfinite(p.clearance_period_s) && p.clearance_period_s >= 0.0 && p.clearance_period_s <= 60.0))
    return fmt::format("sim.clearance_period_s = {} is out of range [0, 60]", p.clearance_period_s);
  if (!(std::isfinite(p.clearance_search_m) && p.clearance_search_m > 0.0))
    return fmt::format("sim.clearance_search_m = {} must be positive", p.clearance_search_m);
  if (std::string m = validate(p.wind); !m.empty()) return m;
  if (std::string m = validate(p.sensors); !m.empty()) return m;
  if (std::string m = validate(p.autopilot); !m.empty()) return m;
  if (p.gains)
    if (std::string m = flight::validate(*p.gains); !m.empty()) return "sim." + m;
  if (p.laser_enabled) {
    if (std::string m = validate(p.laser); !m.empty()) return m;
    flight::ReactiveParams reactive = p.reactive;
    if (reactive.avoidance.turn_radius_m == 0.0) reactive.avoidance.turn_radius_m = 1.0;  // the mission's, checked there
    if (std::string m = validate(reactive); !m.empty()) return m;
  }
  if (p.model == aircraft::ModelKind::kSixDof) {
    if (std::string m = validate(p.airframe); !m.empty()) return m;
  } else if (std::string m = validate(p.guidance); !m.empty()) {
    return m;
  }
  return {};
}

Simulation::Simulation(const world::World& world, Mission mission, SimParams params, const world::World* map)
    : truth_(&world), map_(map ? map : &world), mission_(std::move(mission)), params_(std::move(params)) {
  if (params_.keep_records) {
    recorder_.emplace(result_);
    observers_.push_back(&*recorder_);
  }
}

Simulation::~Simulation() = default;

double Simulation::time_s() const { return model_ ? model_->state().time_s : 0.0; }
const aircraft::AircraftState& Simulation::truth() const { return model_->state(); }

std::string Simulation::init() {
  auto fail = [&](SimStatus status, std::string message) {
    result_.status = status;
    result_.message = message;
    done_ = true;
    return message;
  };
  if (std::string m = validate(params_); !m.empty()) return fail(SimStatus::kBadInput, m);
  if (std::string m = planning::validate(mission_.flight); !m.empty()) return fail(SimStatus::kBadInput, m);
  if (mission_.waypoints.size() < 2) return fail(SimStatus::kBadInput, "a mission needs at least two waypoints");
  for (const Vec3& w : mission_.waypoints) {
    if (!w.allFinite()) return fail(SimStatus::kBadInput, "a mission waypoint is not finite");
  }
  planning::FlightConstraints& flight = mission_.flight;
  if (flight.mode == planning::AltitudeMode::kConstantHeight && !(flight.height_agl_m > 0.0)) {
    const Vec3& w0 = mission_.waypoints.front();
    flight.height_agl_m = geometry::altitude_of(w0) - truth_->terrain().height_at(geometry::horizontal(w0));
    if (!(flight.height_agl_m > 0.0))
      return fail(SimStatus::kBadInput, "constant-height mission: the first waypoint is not above the terrain");
  }

  // The model, and the autopilot's gains: given, or designed for the model flown.
  const double airspeed = params_.autopilot.airspeed_mps;
  flight::AutopilotGains gains;
  if (params_.model == aircraft::ModelKind::kSixDof) {
    if (params_.gains) {
      gains = *params_.gains;
    } else {
      const tuning::GainsDesign design = tuning::design_gains_for(params_.autopilot, params_.airframe);
      if (!design.ok()) return fail(design.trimmed ? SimStatus::kBadInput : SimStatus::kTrimFailed, design.error);
      gains = design.gains;
    }
    model_ = std::make_unique<aircraft::RigidBodyModel>(params_.airframe);
  } else {
    gains = params_.gains ? *params_.gains : tuning::design_gains(params_.autopilot, params_.guidance);
    model_ = std::make_unique<aircraft::GuidanceModel>(params_.guidance);
  }
  autopilot_ = std::make_unique<flight::Autopilot>(params_.autopilot, gains);
  autopilot_->arm(true);  // the aircraft starts in the air, its motor running
  if (std::string m = autopilot_->load_mission(mission_.waypoints, flight); !m.empty())
    return fail(SimStatus::kBadInput, m);
  const auto& pieces = autopilot_->trajectory();
  if (pieces.empty()) return fail(SimStatus::kBadInput, "the mission has no path to fly");

  // The trajectory the autopilot will fly, for reports.
  double total_length = 0.0;
  for (const auto& piece : pieces) {
    planning::FlownPiece fp;
    fp.is_arc = piece.is_arc;
    fp.segment = piece.segment;
    fp.arc = piece.arc;
    result_.planned_trajectory.push_back(fp);
    total_length += piece.length_m;
  }

  // Start on the first piece, on its course, at its altitude.
  const auto& first = pieces.front();
  aircraft::InitialCondition ic;
  ic.position_ned_m = {first.start_ne_m.x(), first.start_ne_m.y(), -first.start_alt_m};
  ic.course_rad = first.is_arc
                      ? geometry::heading_of((first.arc.sweep_rad >= 0 ? 1.0 : -1.0) *
                                             Vec2{-std::sin(first.arc.start_angle_rad), std::cos(first.arc.start_angle_rad)})
                      : geometry::heading_of(first.path.direction_ne);
  ic.airspeed_mps = airspeed;
  wind_ = std::make_unique<aircraft::WindModel>(params_.wind, geometry::derive_seed(params_.seed, kWindStream));
  sensors_ = std::make_unique<aircraft::SensorSuite>(params_.sensors, geometry::derive_seed(params_.seed, kSensorStream));
  if (params_.laser_enabled) {
    laser_ = std::make_unique<aircraft::LaserRanger>(params_.laser, geometry::derive_seed(params_.seed, kLaserStream));
    flight::ReactiveParams reactive = params_.reactive;
    reactive.scan.laser = params_.laser.reach;  // the hardware's reach, as the flight software's parameter
    // The climb the last resort counts on, as the flight software would be set up: 60 % of the
    // airframe's steady climb at full throttle, since it climbs banked on a side.
    if (reactive.climb_angle_rad < 0.0) {
      const aircraft::ClimbEnvelope e = climb_limits(params_, airspeed);
      reactive.climb_angle_rad = e.why.empty() ? kClimbShare * e.max_climb_rad : 0.0;
    }
    autopilot_->enable_reactive(reactive, geometry::derive_seed(params_.seed, kScanStream), map_);
  }
  if (std::string m = model_->reset(ic, params_.wind.steady_ned_mps); !m.empty())
    return fail(SimStatus::kTrimFailed, m);

  // Default budget: three times the trajectory at the slowest groundspeed the wind allows.
  const double slowest = std::max(airspeed - params_.wind.steady_ned_mps.head<2>().norm(), 0.25 * airspeed);
  max_time_s_ = params_.max_time_s > 0.0      ? params_.max_time_s
                : !params_.end_with_mission ? std::numeric_limits<double>::infinity()
                                            : 3.0 * total_length / slowest + 60.0;
  if (const double steps = max_time_s_ / params_.dt_s; params_.end_with_mission && steps > kMaxFlightSteps)
    return fail(SimStatus::kBadInput,
                fmt::format("the flight would take {:.3g} steps ({:.0f} s of flight at sim.dt_s = {:g} s), more than the "
                            "{:.0e} a run may ask for; raise sim.dt_s or lower sim.max_time_s",
                            steps, max_time_s_, params_.dt_s, kMaxFlightSteps));
  last_position_ = model_->state().position_ned_m;
  last_clearance_m_ = truth_->clearance_m(last_position_, params_.clearance_search_m);
  result_.summary.min_clearance_m = last_clearance_m_;
  result_.summary.min_airspeed_mps = model_->state().airspeed_mps;
  {
    FlightSummary& summary = result_.summary;
    const TrackingBounds& b = params_.tracking;
    const double margin = std::max(mission_.flight.clearance_m, kMinTrackingBoundM);
    summary.cross_track_bound_m = b.cross_track_m.value_or(margin);
    summary.altitude_bound_m = b.altitude_m.value_or(margin);
    summary.airspeed_bound_mps = b.airspeed_fraction * airspeed;
    summary.bounds_margin_m = params_.laser_enabled && params_.reactive.replan.enabled ? params_.reactive.replan.bounds_margin_m : 0.0;
    rejoin_budget_s_ = std::max(20.0, 10.0 * mission_.flight.turn_radius_m / airspeed);
  }
  result_.summary.min_clearance_position_ned_m = last_position_;
  emit({0.0, EventKind::kStart, last_position_, first.leg,
                            fmt::format("{} model, {:.1f} m/s, {} pieces", to_string(model_->kind()),
                                        airspeed, pieces.size())});
  record_telemetry(model_->state());
  next_telemetry_s_ = params_.telemetry_period_s;
  next_clearance_s_ = params_.clearance_period_s;
  last_piece_ = autopilot_->trajectory_piece();
  mission_version_ = autopilot_->status().mission_version;
  flown_waypoints_ = autopilot_->mission_waypoints();
  return {};
}

void Simulation::emit(Event event) {
  for (FlightObserver* o : observers_) o->on_event(event);
}

void Simulation::subscribe(FlightObserver* observer) {
  if (observer && std::find(observers_.begin(), observers_.end(), observer) == observers_.end())
    observers_.push_back(observer);
}

void Simulation::unsubscribe(FlightObserver* observer) {
  observers_.erase(std::remove(observers_.begin(), observers_.end(), observer), observers_.end());
}

std::string Simulation::add_popup(PopupBox box) {
  if (box.id.empty()) box.id = fmt::format("popup {} put in flight", popups_added_ + 1);
  if (std::string m = validate(std::vector<PopupBox>{box}); !m.empty()) return m;
  ++popups_added_;
  world::World truth = with_popups(*truth_, {box});
  truth_with_popups_ = std::move(truth);
  truth_ = &*truth_with_popups_;
  return {};
}

bool Simulation::step() {
  if (done_) return false;
  const aircraft::AircraftState& truth = model_->state();
  const double terrain = truth_->terrain().height_at(geometry::horizontal(truth.position_ned_m));
  vehicle::SensorReadings readings = sensors_->sample(truth, terrain);
  std::size_t laser_record = kNoRecord;
  std::optional<LaserRecord> shot;
  if (laser_ && laser_->due(truth.time_s)) {
    // The aircraft says where to point; the simulated laser fires there from the true state.
    const reactive::ScanAim aim = autopilot_->laser_aim();
    const aircraft::LaserShot fired = laser_->fire(truth, aim.gimbal, *truth_);
    readings.laser = {true, truth.time_s, fired.gimbal, fired.hit, fired.range_m, ++laser_shots_};
    LaserRecord rec;
    rec.t_s = truth.time_s;
    rec.origin_ned_m = fired.origin_ned_m;
    rec.end_ned_m = fired.origin_ned_m + (fired.hit ? fired.range_m : params_.laser.reach.range_m) * fired.direction_ned;
    rec.hit = fired.hit;
    rec.dropout = fired.dropout;
    rec.dimension_scan = aim.purpose == reactive::ScanAim::Purpose::kDimension;
    rec.probe = aim.purpose == reactive::ScanAim::Purpose::kProbe;
    result_.summary.probe_shots += rec.probe ? 1 : 0;
    // Kept (and told to observers) once the aircraft has said what it made of the return.
    laser_record = recorder_ ? result_.laser.size() : kNoRecord;
    shot = rec;
    emit(
        {truth.time_s, EventKind::kLaserShot, rec.end_ned_m, autopilot_->status().leg,
         fmt::format("{} scan, azimuth {:.1f} deg, elevation {:.1f} deg: {}",
                     rec.probe ? "probe" : (rec.dimension_scan ? "dimension" : "trajectory"),
                     geometry::rad_to_deg(fired.gimbal.azimuth_rad), geometry::rad_to_deg(fired.gimbal.elevation_rad),
                     fired.hit ? fmt::format("hit at {:.1f} m", fired.range_m)
                              : (fired.dropout ? std::string("dropout") : std::string("nothing within range"))),
         laser_record});
  }
  last_commands_ = autopilot_->update(readings, params_.dt_s);
  const Vec3 wind = wind_->step(params_.dt_s, truth.airspeed_mps, truth.roll_rad, truth.pitch_rad, truth.yaw_rad);
  model_->step(last_commands_, wind, params_.dt_s);
  ++steps_;
  const aircraft::AircraftState& s = model_->state();
  const double t = s.time_s;
  FlightSummary& summary = result_.summary;
  if (laser_) record_reactive(s, shot ? &*shot : nullptr);
  if (!observers_.empty()) {
    const StepView view{s, readings, last_commands_, autopilot_->status(), autopilot_->estimate()};
    for (FlightObserver* o : observers_) o->on_step(view);
  }
  summary.distance_flown_m += (s.position_ned_m - last_position_).norm();
  {
    const geometry::Box2& fence = map_->bounds().horizontal;
    const Vec2 p = s.position_ned_m.head<2>();
    const Vec2 out = (fence.min - p).cwiseMax(p - fence.max).cwiseMax(0.0);
    summary.max_outside_bounds_m = std::max(summary.max_outside_bounds_m, out.norm());
  }

  // The flight computer's progress along its kappa-trajectory, as it reports it (read afresh
  // at each use: an observer told of an event may command it).
  const flight::Autopilot& computer = *autopilot_;
  const std::vector<flight::ManagedPiece>& pieces = computer.trajectory();
  const auto mission_finished = [&] { return computer.trajectory_piece() >= pieces.size(); };
  const auto distance_to_mission_m = [&](const Vec2& p) {
    return flight::distance_to_trajectory_m(pieces, computer.trajectory_piece(), p);
  };
  if (computer.status().mission_version != mission_version_) {
    // Replanned in flight: the new mission's pieces from its first.
    mission_version_ = computer.status().mission_version;
    flown_waypoints_ = computer.mission_waypoints();
    last_piece_ = computer.trajectory_piece();
  }
  while (last_piece_ < computer.trajectory_piece()) {
    const auto& ended = pieces[last_piece_];
    ++last_piece_;
    const bool leg_done = last_piece_ >= pieces.size() || pieces[last_piece_].leg != ended.leg;
    if (leg_done) {
      summary.waypoints_reached = ended.leg;
      emit({t, EventKind::kWaypointSwitch, s.position_ned_m, last_piece_ < pieces.size() ? pieces[last_piece_].leg : ended.leg,
            fmt::format("reached waypoint {}", ended.leg)});
    }
    if (last_piece_ < pieces.size()) {
      const auto& next = pieces[last_piece_];
      emit({t, EventKind::kPieceSwitch, s.position_ned_m, next.leg,
                                next.is_arc ? fmt::format("corner arc {} ({} turn, radius {:.0f} m)",
                                                          next.corner_piece, next.arc.sweep_rad > 0 ? "right" : "left",
                                                          next.arc.radius_m)
                                            : std::string("straight leg")});
    }
  }

  // Truth tracking error from the kappa-trajectory piece being flown (leaving the mission on
  // purpose is measured apart, in max_avoidance_offset_m).
  // Away from the mission on command (a circle, the way home) the mission's pieces wait: no
  // tracking error is measured from them, as none is while avoiding.
  const flight::AutopilotStatus& st = autopilot_->status();
  const bool off_mission = st.mode != flight::FlightMode::kAuto || st.paused;
  if (off_mission) {
    rejoining_ = true;
    rejoin_started_t_s_ = t;
  } else if (!mission_finished() && st.avoiding) {
    summary.max_avoidance_offset_m =
        std::max(summary.max_avoidance_offset_m, distance_to_mission_m(s.position_ned_m.head<2>()));
    summary.time_avoiding_s += params_.dt_s;
    rejoining_ = true;
    rejoin_started_t_s_ = t;
  } else if (!mission_finished()) {
    const double e = distance_to_mission_m(s.position_ned_m.head<2>());
    summary.max_cross_track_m = std::max(summary.max_cross_track_m, e);
    if (rejoining_ && e <= summary.cross_track_bound_m) rejoining_ = false;
    // A rejoin may take as long as flying ten turn radii (at least 20 s); after that the error
    // counts again, so an aircraft that never comes back is not "held".
    if (rejoining_ && t - rejoin_started_t_s_ > rejoin_budget_s_) rejoining_ = false;
    if (!rejoining_ && e > summary.max_cross_track_tracking_m) {
      summary.max_cross_track_tracking_m = e;
      max_cross_track_t_s_ = t;
    }
    cross_track_sq_sum_ += e * e;
    ++cross_track_count_;
  }

  {
    const double altitude_error = std::abs(geometry::altitude_of(s.position_ned_m) - autopilot_->status().altitude_cmd_m);
    if (altitude_error > summary.max_altitude_error_m) {
      summary.max_altitude_error_m = altitude_error;
      max_altitude_error_t_s_ = t;
    }
    const double airspeed_error = std::abs(s.airspeed_mps - params_.autopilot.airspeed_mps);
    if (airspeed_error > summary.max_airspeed_error_mps) {
      summary.max_airspeed_error_mps = airspeed_error;
      max_airspeed_error_t_s_ = t;
    }
    if (s.airspeed_mps < summary.min_airspeed_mps) {
      summary.min_airspeed_mps = s.airspeed_mps;
      min_airspeed_t_s_ = t;
    }
  }
  track_envelope(s, std::abs(geometry::altitude_of(s.position_ned_m) - autopilot_->status().altitude_cmd_m));
  summary.max_navigation_error_m = std::max(
      summary.max_navigation_error_m,
      (autopilot_->estimate().position_ned_m.head<2>() - s.position_ned_m.head<2>()).norm());

  // Collisions: the straight piece flown over the step against buildings and terrain.
  if (auto hit = truth_->segment_obstruction(last_position_, s.position_ned_m, 0.0);
      hit && hit->kind != world::Obstruction::Kind::kOutOfBounds) {
    summary.collided = true;
    summary.collision = Collision{t, s.position_ned_m, describe(*truth_, *hit)};
    emit({t, EventKind::kCollision, s.position_ned_m, autopilot_->status().leg,
                              fmt::format("hit {}", summary.collision->obstacle)});
    if (params_.stop_on_collision) {
      last_position_ = s.position_ned_m;
      finish("collision", EventKind::kCollision);
      return false;
    }
  }
  last_position_ = s.position_ned_m;

  if (t + 1e-9 >= next_clearance_s_) {
    last_clearance_m_ = truth_->clearance_m(s.position_ned_m, params_.clearance_search_m);
    if (last_clearance_m_ < summary.min_clearance_m) {
      summary.min_clearance_m = last_clearance_m_;
      summary.min_clearance_t_s = t;
      summary.min_clearance_position_ned_m = s.position_ned_m;
    }
    next_clearance_s_ += params_.clearance_period_s;
  }
  if (t + 1e-9 >= next_telemetry_s_) {
    record_telemetry(s);
    next_telemetry_s_ += params_.telemetry_period_s;
  }
  // The mission ends past its last waypoint in auto; home reached on return is not its end.
  if (mission_finished() && params_.end_with_mission && st.mode == flight::FlightMode::kAuto) {
    summary.completed = true;
    summary.waypoints_reached = flown_waypoints_.size() - 1;
    finish("finished", EventKind::kFinished);
    return false;
  }
  if (t >= max_time_s_) {
    finish("timeout", EventKind::kTimeout);
    return false;
  }
  return true;
}

void Simulation::record_reactive(const aircraft::AircraftState& s, LaserRecord* shot) {
  FlightSummary& summary = result_.summary;
  if (shot) {
    shot->seen_as = autopilot_->status().last_return;
    for (FlightObserver* o : observers_) o->on_laser(*shot);
    ++summary.laser_shots;
    if (shot->seen_as == flight::ReturnKind::kObstacle) ++summary.obstacle_returns;
  }
  const std::optional<flight::DecisionReport> report = autopilot_->decision_report();
  if (!report) return;
  summary.replans_failed = report->replans_run - summary.replans;
  if (report->decisions == decisions_seen_) return;
  decisions_seen_ = report->decisions;
  const flight::ReactiveDecision& d = report->decision;
  DecisionRecord rec{d, {}, {}, {}, {}, {}};
  if (d.kind != flight::ReactiveDecision::Kind::kResume) {
    rec.points = report->points;
    // A replan or a new free way ran no six steps: the planner's sides are an earlier decision's.
    if (d.kind != flight::ReactiveDecision::Kind::kReplan && d.kind != flight::ReactiveDecision::Kind::kEscape)
      rec.sides = report->sides;
  }
  if (d.replan_tried) {
    rec.mission_before = flown_waypoints_;
    rec.replan_obstacles = report->last_replan.obstacles;
    if (d.kind == flight::ReactiveDecision::Kind::kReplan) rec.mission_after = autopilot_->mission_waypoints();
  }
  switch (d.kind) {
    case flight::ReactiveDecision::Kind::kAvoid: ++summary.avoidances; break;
    case flight::ReactiveDecision::Kind::kUntrackable: ++summary.avoidances; ++summary.untrackable; break;
    case flight::ReactiveDecision::Kind::kSwitch: summary.untrackable_switches += d.side.trackable ? 0 : 1; break;
    case flight::ReactiveDecision::Kind::kResume: ++summary.resumes; break;
    case flight::ReactiveDecision::Kind::kBlocked: ++summary.blocked; break;
    case flight::ReactiveDecision::Kind::kReplan:
      ++summary.replans;
      --summary.replans_failed;
      break;
    case flight::ReactiveDecision::Kind::kEscape: ++summary.escapes; break;
    case flight::ReactiveDecision::Kind::kClimb:
      // Over a pop-up the mission is flown on (nothing avoided); onto a side, avoidance begins.
      summary.avoidances += d.climb_over ? 0 : 1;
      ++summary.climbs;
      summary.climbs_over_popups += d.climb_over ? 1 : 0;
      break;
  }
  std::size_t crossed = 0, untrackable = 0;
  for (const auto& side : rec.sides) {
    crossed += side.crossed ? 1 : 0;
    untrackable += !side.crossed && !side.trackable ? 1 : 0;
  }
  std::string detail;
  if (d.kind == flight::ReactiveDecision::Kind::kResume) {
    detail = "obstacles behind: back to the mission path";
  } else if (d.kind == flight::ReactiveDecision::Kind::kEscape) {
    const double turn_deg = geometry::rad_to_deg(std::abs(d.escape_turn_rad));
    detail = d.escape_orbit
                 ? fmt::format("no side clear of the map and no replan found: orbiting {} over clear ground",
                               d.escape_turn_rad > 0.0 ? "right" : "left")
                 : fmt::format("no side clear of the map and no replan found: {} onto the longest free way, clear for "
                               "{:.0f} m",
                               turn_deg < 1.0 ? std::string("straight on")
                                              : fmt::format("turning {} {:.0f} deg", d.escape_turn_rad > 0.0 ? "right" : "left",
                                                            turn_deg),
                               d.escape_free_m);
    if (d.replan_tried) detail += fmt::format(" (the replan: {})", to_string(d.replan_status));
  } else if (d.kind == flight::ReactiveDecision::Kind::kClimb && d.climb_over) {
    detail = fmt::format("no way round found: the elevation probe put the top of the {} points near the mission path "
                         "below {:.1f} m; climbing to {:.0f} m over them on the mission path",
                         d.points_considered, d.probed_top_m, d.climb_altitude_m);
  } else if (d.kind == flight::ReactiveDecision::Kind::kReplan) {
    const flight::ReplanResult& r = report->last_replan;
    detail = fmt::format("replanned ({}) round {} prisms of laser points in {} iterations: {} waypoints, rejoining the "
                         "mission at its waypoint {}",
                         d.replan_cause == flight::ReactiveDecision::ReplanCause::kStreet
                             ? "no triangle side clear of the map in this street"
                         : d.replan_cause == flight::ReactiveDecision::ReplanCause::kRejoin
                             ? "the way back to the mission crosses a mapped building"
                             : "no side both clear of the map and trackable",
                         r.obstacles.size(), r.iterations, r.waypoints.size(), r.rejoin_waypoint);
  } else {
    detail = fmt::format("{} points within reach, {} sides: {} crossed, {} not trackable in time", d.points_considered,
                         rec.sides.size(), crossed, untrackable);
    if (d.has_side)
      detail += fmt::format("; flying the {} side from ({:.1f}, {:.1f}) to ({:.1f}, {:.1f}), tracked from {:.0f} m ({})",
                            d.side.side < 0 ? "left" : "right", d.side.apex.x(), d.side.apex.y(), d.side.end.x(),
                            d.side.end.y(), d.side.cost_m, d.side.case_one ? "case 1" : "case 2");
    if (d.has_side && !d.side_map_clear) detail += "; no side kept clear of the map's buildings";
    if (d.kind == flight::ReactiveDecision::Kind::kClimb)
      detail += fmt::format("; no side clear of the map's buildings at {:.0f} m and no replan found: climbing to {:.0f} m "
                            "over them", s.altitude_m(), d.climb_altitude_m);
    if (d.replan_tried)
      detail += fmt::format("; a replan was tried first and found none ({})", to_string(d.replan_status));
  }
  const std::size_t record = recorder_ ? result_.decisions.size() : kNoRecord;
  const double decided_t_s = d.t_s;  // `d` is the flight computer's, which an observer may command
  for (FlightObserver* o : observers_) o->on_decision(rec);
  emit({decided_t_s, EventKind::kAvoidance, s.position_ned_m, autopilot_->status().leg, std::move(detail), record});
}

void Simulation::record_telemetry(const aircraft::AircraftState& s) {
  TelemetrySample row;
  row.t_s = s.time_s;
  row.position_ned_m = s.position_ned_m;
  row.airspeed_mps = s.airspeed_mps;
  row.groundspeed_mps = s.groundspeed_mps();
  row.course_rad = s.course_rad();
  row.heading_rad = s.yaw_rad;
  row.roll_rad = s.roll_rad;
  row.pitch_rad = s.pitch_rad;
  row.climb_rate_mps = s.climb_rate_mps();
  row.throttle = s.throttle;
  const flight::AutopilotStatus& st = autopilot_->status();
  const std::vector<flight::ManagedPiece>& pieces = autopilot_->trajectory();
  const std::size_t piece = autopilot_->trajectory_piece();
  const bool mission_finished = piece >= pieces.size();
  row.cross_track_m = mission_finished ? 0.0 : flight::distance_to_trajectory_m(pieces, piece, s.position_ned_m.head<2>());
  // Before the autopilot's first step its command is the first piece's altitude.
  row.altitude_cmd_m = steps_ == 0 ? pieces.front().start_alt_m : st.altitude_cmd_m;
  row.course_cmd_rad = st.course_cmd_rad;
  row.roll_cmd_rad = st.roll_cmd_rad;
  row.active_waypoint = mission_finished ? flown_waypoints_.size() - 1 : pieces[piece].leg;
  row.path_kind = st.path_kind;
  row.clearance_m = last_clearance_m_;
  row.terrain_height_m = truth_->terrain().height_at(geometry::horizontal(s.position_ned_m));
  row.wind_ned_mps = s.wind_ned_mps;
  row.avoiding = st.avoiding;
  row.alpha_rad = s.alpha_rad;
  row.beta_rad = s.beta_rad;
  row.elevator_rad = last_commands_.surfaces.elevator_rad;
  row.aileron_rad = last_commands_.surfaces.aileron_rad;
  row.rudder_rad = last_commands_.surfaces.rudder_rad;
  last_telemetry_t_s_ = row.t_s;
  for (FlightObserver* o : observers_) o->on_telemetry(row);
}

namespace {
constexpr double kStallCountsAfterS = 0.2;
constexpr double kSaturationCountsAfterS = 1.0;
constexpr double kAltitudeErrorCountsAfterS = 1.0;
constexpr double kEpisodeGapS = 0.5;
}  // namespace

void Simulation::track_episode(Episode& e, bool now, double value, const std::string& what, EventKind kind,
                               double min_duration_s, const aircraft::AircraftState& s, bool closing, bool count_short) {
  const double t = s.time_s;
  const auto event = [&](std::string detail) {
    emit({t, kind, s.position_ned_m, autopilot_->status().leg, std::move(detail)});
  };
  const auto begin_event = [&] {
    e.counted = true;
    event(fmt::format("{} since t = {:.1f} s", e.what, e.start_t_s));
  };
  if (now && !closing) {
    if (!e.on) e = {true, false, t, t, value, what};
    e.last_on_t_s = t;
    e.worst = std::max(e.worst, value);
    if (!e.counted && t - e.start_t_s >= min_duration_s) begin_event();
    return;
  }
  if (!e.on) return;
  if (!closing && t - e.last_on_t_s < kEpisodeGapS) return;
  e.on = false;
  if (!e.counted) {
    if (!(closing && count_short)) return;  // too short to count
    begin_event();
  }
  FlightSummary& summary = result_.summary;
  const double duration_s = e.last_on_t_s - e.start_t_s;
  if (kind == EventKind::kStall) {
    ++summary.stalls;
    summary.stall_time_s += duration_s;
  } else if (kind == EventKind::kSaturation) {
    ++summary.saturations;
    summary.saturation_time_s += duration_s;
  } else {
    ++summary.altitude_excursions;
    summary.altitude_excursion_time_s += duration_s;
  }
  event(fmt::format("{} ended after {:.1f} s (worst {:.1f} {})", e.what, duration_s,
                    kind == EventKind::kAltitudeError ? e.worst : geometry::rad_to_deg(e.worst),
                    kind == EventKind::kAltitudeError ? "m" : "deg"));
}

void Simulation::track_envelope(const aircraft::AircraftState& s, double altitude_error_m) {
  FlightSummary& summary = result_.summary;
  if (model_->kind() == aircraft::ModelKind::kSixDof) {
    const aircraft::Airframe& a = params_.airframe;
    const double alpha = std::abs(s.alpha_rad);
    summary.max_alpha_rad = std::max(summary.max_alpha_rad, alpha);
    // The episodes' descriptions are written only when one begins (this runs every step).
    const bool stalled = alpha > a.alpha0_rad;
    track_episode(stall_, stalled, alpha,
                  stalled && !stall_.on
                      ? fmt::format("angle of attack beyond the {:.1f} deg stall", geometry::rad_to_deg(a.alpha0_rad))
                      : std::string(),
                  EventKind::kStall, kStallCountsAfterS, s);
    // A surface at its limit: the loops ask for more than the aircraft has.
    const vehicle::ControlSurfaces& u = last_commands_.surfaces;
    std::string at_limit;
    double worst = 0.0;
    const auto check = [&](const char* name, double value, double limit) {
      if (limit > 0.0 && std::abs(value) >= limit * (1.0 - 1e-9)) {
        at_limit += (at_limit.empty() ? "" : ", ") + std::string(name);
        worst = std::max(worst, std::abs(value));
      }
    };
    check("elevator", u.elevator_rad, a.elevator_limit_rad);
    check("aileron", u.aileron_rad, a.aileron_limit_rad);
    if (a.has_rudder) check("rudder", u.rudder_rad, a.rudder_limit_rad);
    track_episode(saturation_, !at_limit.empty(), worst,
                  saturation_.on || at_limit.empty() ? std::string() : at_limit + " at its limit", EventKind::kSaturation,
                  kSaturationCountsAfterS, s);
  }
  const bool off = altitude_error_m > summary.altitude_bound_m;
  track_episode(altitude_excursion_, off, altitude_error_m,
                off && !altitude_excursion_.on
                    ? fmt::format("altitude more than {:.1f} m off its command", summary.altitude_bound_m)
                    : std::string(),
                EventKind::kAltitudeError, kAltitudeErrorCountsAfterS, s);
}

void Simulation::finish(const std::string& reason, EventKind kind) {
  done_ = true;
  const aircraft::AircraftState& s = model_->state();
  // Episodes still going at the end are closed: counted if they had lasted long enough, or if
  // the flight ended in a collision (a stall just before it is part of its story).
  for (auto [episode, k] : {std::pair{&stall_, EventKind::kStall}, std::pair{&saturation_, EventKind::kSaturation},
                            std::pair{&altitude_excursion_, EventKind::kAltitudeError}})
    track_episode(*episode, false, 0.0, episode->what, k, 0.0, s, /*closing=*/true,
                  /*count_short=*/kind == EventKind::kCollision);
  FlightSummary& summary = result_.summary;
  summary.end_reason = reason;
  summary.flight_time_s = s.time_s;
  summary.rms_cross_track_m =
      cross_track_count_ > 0 ? std::sqrt(cross_track_sq_sum_ / static_cast<double>(cross_track_count_)) : 0.0;
  judge_tracking();
  if (kind != EventKind::kCollision)
    emit({s.time_s, kind, s.position_ned_m, autopilot_->status().leg, reason});
  if (last_telemetry_t_s_ < s.time_s) record_telemetry(s);
}

void Simulation::judge_tracking() {
  FlightSummary& summary = result_.summary;
  auto& out = summary.tracking_exceeded;
  out.clear();
  if (summary.max_cross_track_tracking_m > summary.cross_track_bound_m)
    out.push_back(fmt::format("cross-track {:.1f} m > {:.1f} m at t = {:.1f} s", summary.max_cross_track_tracking_m,
                              summary.cross_track_bound_m, max_cross_track_t_s_));
  if (summary.max_altitude_error_m > summary.altitude_bound_m)
    out.push_back(fmt::format("altitude error {:.1f} m > {:.1f} m at t = {:.1f} s", summary.max_altitude_error_m,
                              summary.altitude_bound_m, max_altitude_error_t_s_));
  if (summary.max_airspeed_error_mps > summary.airspeed_bound_mps)
    out.push_back(fmt::format("airspeed error {:.1f} m/s > {:.1f} m/s at t = {:.1f} s", summary.max_airspeed_error_mps,
                              summary.airspeed_bound_mps, max_airspeed_error_t_s_));
  if (model_->kind() == aircraft::ModelKind::kSixDof && summary.min_airspeed_mps < params_.airframe.min_airspeed_mps)
    out.push_back(fmt::format("airspeed {:.1f} m/s below the airframe's minimum {:.1f} m/s at t = {:.1f} s",
                              summary.min_airspeed_mps, params_.airframe.min_airspeed_mps, min_airspeed_t_s_));
  summary.tracking_held = out.empty();
}

void Simulation::stop(const std::string& reason) {
  if (!done_ && model_) finish(reason, EventKind::kTimeout);
}

FlightResult Simulation::take_result() { return std::move(result_); }

aircraft::ClimbEnvelope climb_limits(const SimParams& p, double airspeed_mps) {
  if (p.model == aircraft::ModelKind::kSixDof) return aircraft::climb_envelope(p.airframe, airspeed_mps, p.autopilot.pitch_limit_rad);
  aircraft::ClimbEnvelope e;
  e.max_climb_rad = std::asin(std::min(1.0, p.guidance.max_climb_rate_mps / airspeed_mps));
  e.max_descent_rad = std::asin(std::min(1.0, p.guidance.max_descent_rate_mps / airspeed_mps));
  return e;
}

FlightResult fly(const world::World& world, const Mission& mission, const SimParams& params,
                 const world::World* map) {
  Simulation sim(world, mission, params, map);
  if (!sim.init().empty()) return sim.take_result();
  while (sim.step()) {
  }
  return sim.take_result();
}

}  // namespace mavoid::sim

namespace mavoid::sim {

std::string validate(const std::vector<PopupBox>& popups) {
  for (std::size_t i = 0; i < popups.size(); ++i) {
    const PopupBox& b = popups[i];
    const auto bad = [&](const char* field, double v, const char* range) {
      return fmt::format("popups[{}].{} = {} is out of range {}", i, field, v, range);
    };
    if (!(std::abs(b.center_ne_m.x()) <= 1e6)) return bad("north_m", b.center_ne_m.x(), "[-1e6, 1e6]");
    if (!(std::abs(b.center_ne_m.y()) <= 1e6)) return bad("east_m", b.center_ne_m.y(), "[-1e6, 1e6]");
    if (!(b.width_n_m > 0.0 && b.width_n_m <= 10000.0)) return bad("width_n_m", b.width_n_m, "(0, 10000]");
    if (!(b.width_e_m > 0.0 && b.width_e_m <= 10000.0)) return bad("width_e_m", b.width_e_m, "(0, 10000]");
    if (!(b.height_m > 0.0 && b.height_m <= 10000.0)) return bad("height_m", b.height_m, "(0, 10000]");
  }
  return {};
}

// The horizontal point at this fraction of the waypoint path's horizontal length.
Vec2 point_along(const std::vector<Vec3>& waypoints, double fraction) {
  double total = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    total += (geometry::horizontal(waypoints[i]) - geometry::horizontal(waypoints[i - 1])).norm();
  double left = fraction * total;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const Vec2 a = geometry::horizontal(waypoints[i - 1]), b = geometry::horizontal(waypoints[i]);
    const double leg = (b - a).norm();
    if (left <= leg && leg > 0.0) return a + (left / leg) * (b - a);
    left -= leg;
  }
  return geometry::horizontal(waypoints.back());
}

world::World with_popups(const world::World& map, const std::vector<PopupBox>& popups) {
  std::vector<world::Building> buildings;
  for (std::size_t i = 0; i < popups.size(); ++i) {
    const PopupBox& p = popups[i];
    const Vec2 half{0.5 * p.width_n_m, 0.5 * p.width_e_m};
    world::Building b;
    b.footprint = geometry::make_rectangle(p.center_ne_m - half, p.center_ne_m + half);
    double ground = map.terrain().height_at(p.center_ne_m);
    for (const Vec2& corner : b.footprint.vertices) ground = std::min(ground, map.terrain().height_at(corner));
    b.base_alt_m = ground;
    b.top_alt_m = map.terrain().height_at(p.center_ne_m) + p.height_m;
    b.id = p.id.empty() ? fmt::format("popup {}", i + 1) : p.id;
    buildings.push_back(std::move(b));
  }
  return map.with_buildings(buildings);
}

}  // namespace mavoid::sim
