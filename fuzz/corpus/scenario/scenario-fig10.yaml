# Paper Fig. 10 (section VI.A, simulation): the aircraft is sent along a straight waypoint path
# straight through a 20 m wide building that its map does not hold. The laser (3 Hz, scanning)
# finds it; the reactive planner of section IV.B flies round it on a triangle side and returns
# to the path. Parameters as the paper gives them: turning radius 30 m, triangle_length 90 m
# (3 r_t, Theorem V.1), triangle_width 35 m. Not stated in the paper, chosen: the building's
# height (60 m, above the 40 m flight), its depth (square), the airspeed (20 m/s: the
# Aerosonde sinks below about 17 m/s) and an open, flat field round it.
name: fig10
description: Paper Fig. 10, one 20 m pop-up building on a straight path; r_t 30 m, triangle 90 x 35 m, laser 3 Hz
seed: 1

world:
  city: {blocks_per_side: 13, built_fraction: 0}   # an empty 1 km field (no mapped buildings)

mission:
  waypoints: [[40, 500, 40], [1000, 500, 40]]
  mode: constant-altitude
  turn_radius_m: 30

aircraft:
  model: 6dof
  airframe: aerosonde
  airspeed_mps: 20

popups:
  - {center_ne_m: [520, 500], size_m: [20, 20], height_m: 60, id: "Fig. 10 building"}

laser:
  rate_hz: 3

reactive:
  triangle_length_m: 90
  triangle_width_m: 35
  turn_radius_m: 30
