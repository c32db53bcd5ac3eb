s# A square of waypoints flown as given (no planning) over open flat ground by the guidance
# model of paper section IV.A (eqs. 2-6), climbing and descending at a constant gradient
# between 60 m and 90 m on alternate legs (constant-climb mode, section III.D). A check of
# the path manager's kappa-corners and the altitude hold, with no obstacle in the way.
name: waypoints-square
description: 320 m square, alternate legs climbing 60 m to 90 m and back, guidance model, no buildings
seed: 1

world:
  city:                    # an empty city: bounds and flat ground, no buildings
    blocks_per_side: 6
    built_fraction: 0

mission:
  waypoints:               # [north, east, altitude] in metres
    - [80, 80, 60]
    - [400, 80, 90]
    - [400, 400, 60]
    - [80, 400, 90]
    - [80, 80, 60]
  mode: constant-climb
  turn_radius_m: 50
  kappa: 1
  max_climb_deg: 15
  max_descent_deg: 15

aircraft:
  model: guidance
  airspeed_mps: 20
  guidance:
    roll_limit_deg: 45
    max_climb_rate_mps: 3
    max_descent_rate_mps: 3

sensors:
  perfect: true

sim:
  dt_s: 0.01
  telemetry_rate_hz: 20
