# Saunders, Call, Curtis, Beard and McLain, "Static and dynamic obstacle avoidance in
# miniature air vehicles" (AIAA Infotech@Aerospace 2005), section VI: the random city of
# 10 x 10 blocks with 30 m streets, planned corner to corner at a constant 50 m altitude with
# a 50 m turn radius (section VI.B), then flown by the 6-DOF model in still air. The airframe is
# the Aerosonde of Beard and McLain appendix E at 20 m/s (a 50 m turn is then a 39 deg bank):
# the paper's size of aircraft flies the same city in paper-city-small.yaml (Ultra Stick 25e),
# and the book's Zagi has no rudder and too little yaw stiffness to hold a banked turn
# (docs/flight-simulation.md).
name: paper-city
description: Paper section VI - random city, corner to corner at 50 m, 50 m turn radius, 6-DOF Aerosonde at 20 m/s, no wind
seed: 1

world:
  city: {}                 # world::CityParams defaults: the paper's city (30 m streets)

mission:
  start: [0, 0, 50]        # the south-west intersection, as `mavoid plan` defaults
  goal: [800, 800, 50]     # the north-east one: 10 blocks x (30 m street + 50 m building)
  mode: constant-altitude
  altitude_m: 50
  turn_radius_m: 50        # section VI.B
  kappa: 1                 # fillet corners (section III.C)
  clearance_m: 5

planner:
  time_limit_s: 1
  smooth: true

aircraft:
  model: 6dof
  airframe: aerosonde      # Beard and McLain appendix E (airframes/aerosonde.yaml holds the same)
  airspeed_mps: 20

wind:
  steady_ned_mps: [0, 0, 0]
  gusts: off

sim:
  dt_s: 0.01
  telemetry_rate_hz: 10
  stop_on_collision: true
