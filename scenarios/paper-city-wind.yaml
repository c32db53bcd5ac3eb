# The paper-city scenario flown in wind: paper section VII.A reports flights in wind of about
# 30 % of the airspeed. Here the Aerosonde at 20 m/s (as in paper-city.yaml) in 6 m/s
# (30 % of 20 m/s) steady from the west (blowing towards the east, NED [0, 6, 0]: a
# crosswind on the northbound legs, a tail wind on the eastbound ones), with light Dryden
# gusts (Beard and McLain Table 4.1, low altitude: sigma_u = sigma_v = 1.06 m/s,
# sigma_w = 0.7 m/s, L_u = L_v = 200 m, L_w = 50 m).
name: paper-city-wind
description: Paper city at 50 m, Aerosonde at 20 m/s in a 6 m/s west wind (30 % of airspeed) and light gusts, 6-DOF
seed: 1

world:
  city: {}

mission:
  start: [0, 0, 50]
  goal: [800, 800, 50]
  mode: constant-altitude
  altitude_m: 50
  turn_radius_m: 69          # 50 m in still air; downwind the groundspeed is 26 m/s: (20 + 6)^2 / (g tan 45 deg) = 69 m
  kappa: 1
  clearance_m: 5

planner:
  time_limit_s: 1

aircraft:
  model: 6dof
  airframe: aerosonde
  airspeed_mps: 20

wind:
  steady_ned_mps: [0, 6, 0]   # from the west (270 deg), 6 m/s
  gusts: light

sim:
  dt_s: 0.01
  telemetry_rate_hz: 10
