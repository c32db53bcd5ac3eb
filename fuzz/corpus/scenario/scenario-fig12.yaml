# Paper Fig. 12 (section VII.B, flight test): a 50 m tall, 35 m square building among buildings
# about 20 m tall; the waypoint path runs south to north through it at 40 m. r_t about 30 m,
# triangle_length 90 m, triangle_width 55 m "to ensure that one detected point on the building
# generated a path sufficiently to the side of the building". The aircraft turned away about
# 90 m before it and resumed the original path after passing it.
# Here the 20 m buildings are on the map (a city of 35 m blocks and 30 m streets, every roof at
# 20 m) and the tall one is not: it stands on block (4, 3) as a pop-up. The hardware's laser
# was fixed forward at 10 Hz, and so is this one (`fixed_forward: true`, mounted to look along the
# flight path in cruise; the paper gives no mounting angle); mavoid fly --laser-hz 3
# flies the scanning laser of the simulations instead.
name: fig12
description: Paper Fig. 12 flight test, a 35 m square 50 m pop-up among 20 m buildings, flown south to north at 40 m; triangle_width 55 m
seed: 1

world:
  city: {street_width_m: 30, building_width_m: 35, mean_height_m: 20, height_sd_m: 0, blocks_per_side: 8}

mission:
  waypoints: [[-10, 227.5, 40], [530, 227.5, 40]]   # along block column 3, through block (4, 3)
  mode: constant-altitude
  turn_radius_m: 30

aircraft:
  model: 6dof
  airframe: aerosonde
  airspeed_mps: 20

popups:
  - {center_ne_m: [292.5, 227.5], size_m: [35, 35], height_m: 50, id: "Fig. 12 tower"}

laser:
  fixed_forward: true
  fixed_elevation_deg: -9.9   # along the flight path: the Aerosonde's trim pitch at 20 m/s is 9.9 deg
  rate_hz: 10

reactive:
  triangle_length_m: 90
  triangle_width_m: 55
  turn_radius_m: 30
