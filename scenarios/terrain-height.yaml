# Constant-height flight (paper section III.D) over real terrain: the San Francisco 1 arc-second
# GeoTIFF tile elevation1.tif (Debian package python-osmnx-doc; fetch it with
# scripts/fetch-test-data.sh, which puts it in test-data/). The origin is the tile's centre;
# the tile spans about 585 m east-west and 1140 m north-south round it. Start and goal lie
# about 60 m inside its south-west and north-east corners; their altitudes are replaced by
# height_agl_m above the terrain when the planner places them on the mode's surface.
name: terrain-height
description: 80 m above the San Francisco terrain (elevation1.tif), south-west to north-east, guidance model
seed: 1

world:
  dem: [../test-data/elevation1.tif]
  origin: [37.7952778, -122.4059722, 0]   # the tile's centre (gdalinfo), at mean sea level

mission:
  start: [-500, -220, 0]
  goal: [500, 220, 0]
  mode: constant-height
  height_agl_m: 80
  turn_radius_m: 50
  max_climb_deg: 25
  max_descent_deg: 25
  clearance_m: 5

planner:
  time_limit_s: 2

aircraft:
  model: guidance
  airspeed_mps: 20
  guidance:
    max_climb_rate_mps: 6
    max_descent_rate_mps: 6

sim:
  dt_s: 0.01
  telemetry_rate_hz: 10
