# Both halves of the paper in one flight: the a priori planner (section III) plans through the
# paper's city, as in paper-city-wind.yaml (Aerosonde at 20 m/s, 30 % wind, light gusts), and
# two buildings that its map does not hold stand on the planned path: 20 m square towers,
# 100 m tall, one early on the first leg and one on the last. The laser (3 Hz, scanning) finds
# them; the reactive planner (section IV.B) flies round each and returns to the plan.
# Pop-ups are placed on the path once it is planned (popups_on_path), so they stay on it
# whatever the seed plans; where one falls in a street narrower than triangle_width, neither
# side is clear of the mapped buildings and the 2-D planner of the paper cannot avoid it
# (docs/reactive.md, "Limits").
name: paper-city-popups
description: Paper city at 50 m in 30 % wind with two 100 m pop-up towers on the planned path; laser 3 Hz, triangles 120 x 35 m
seed: 1

world:
  city: {}

mission:
  start: [0, 0, 50]
  goal: [800, 800, 50]
  mode: constant-altitude
  altitude_m: 50
  turn_radius_m: 69          # as paper-city-wind.yaml: the downwind radius the aircraft can hold
  kappa: 1
  clearance_m: 5

planner:
  time_limit_s: 1

aircraft:
  model: 6dof
  airframe: aerosonde
  airspeed_mps: 20

wind:
  steady_ned_mps: [0, 6, 0]
  gusts: light

popups_on_path:
  - {fraction: 0.08, size_m: [20, 20], height_m: 100}
  - {fraction: 0.9, size_m: [20, 20], height_m: 100}

laser:
  rate_hz: 3

reactive:
  # r_t is the mission's 69 m: triangle_length is 1.7 r_t, below Theorem V.1's 3 r_t. Fig. 10's
  # 90 m (1.3 r_t here) left the aircraft sides step 5 found it could not track in time.
  triangle_length_m: 120
  triangle_width_m: 35
