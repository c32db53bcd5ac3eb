# The paper's two halves flown by an aircraft of the paper's size class: the Ultra Stick 25e
# (airframes/ultrastick25e.yaml: 1.26 m span, 1.8 kg; the paper's are "under 48 inches") at
# 17 m/s through the paper's city, in 30 % wind (5.1 m/s) with light gusts, with two 100 m
# pop-up towers on the planned path that the laser finds and the reactive planner flies round.
# Its downwind turns need 42 m at 50 deg of bank, so the paper's 50 m radius serves (the
# Aerosonde at 20 m/s needs 58 m in 30 % wind: paper-city-popups.yaml).
name: paper-city-small
description: Paper city at 50 m, Ultra Stick 25e at 17 m/s in 30 % wind and light gusts, two 100 m pop-up towers on the path; 6-DOF
seed: 8                    # seeds 1-8 all fly it without collision; docs/flight-simulation.md gives the spread

world:
  city: {}

mission:
  start: [0, 0, 50]
  goal: [800, 800, 50]
  mode: constant-altitude
  altitude_m: 50
  turn_radius_m: 50
  kappa: 1
  clearance_m: 5

planner:
  time_limit_s: 1

aircraft:
  model: 6dof
  airframe: ultrastick25e
  airspeed_mps: 17

wind:
  steady_ned_mps: [0, 5.1, 0]
  gusts: light

popups_on_path:
  - {fraction: 0.08, size_m: [20, 20], height_m: 100}
  - {fraction: 0.9, size_m: [20, 20], height_m: 100}

laser:
  rate_hz: 3

reactive:
  triangle_length_m: 90
  triangle_width_m: 35
