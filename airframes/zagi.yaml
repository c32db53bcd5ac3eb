# The Zagi flying wing, for the 6-DOF model (aircraft::Airframe; loaded by io::load_airframe).
#
# Source: R. W. Beard and T. W. McLain, "Small Unmanned Aircraft: Theory and Practice",
# Princeton University Press, 2012, appendix E: table E.1 (physical parameters: mass,
# inertia, geometry, propulsion) and table E.2 (aerodynamic coefficients) for the Zagi.
# These are the same numbers as the built-in aircraft::zagi_airframe() (aircraft.airframe: zagi);
# flight_io_test checks that the two agree field by field.
#
# Units: SI; alpha0_rad in radians as published; the actuator limits in degrees (*_deg).
# Not from the tables (the book gives none): the actuator limits (+-30 deg on the elevons'
# elevator and aileron channels; a flying wing has no rudder) and the airspeed envelope
# (12..20 m/s, where level flight still trims with margin on elevator and throttle; turns
# trim only with tens of degrees of sideslip; see src/vehicle/airframe.cpp).
# c_n_beta is +0.00040 (weathercock-stable), as two independent transcriptions of table E.2
# give it; it is too weak to turn the nose with the flight path in a banked turn without a
# rudder (docs/flight-simulation.md), so the default 6-DOF airframe is the Aerosonde
# (airframes/aerosonde.yaml).
name: zagi
source: Beard & McLain, Small Unmanned Aircraft (2012), appendix E, tables E.1 and E.2

# Table E.1: mass and inertia
mass_kg: 1.56
jx_kgm2: 0.1147
jy_kgm2: 0.0576
jz_kgm2: 0.1712
jxz_kgm2: 0.0015

# Table E.1: geometry and air
wing_area_m2: 0.2589        # S
wingspan_m: 1.4224          # b (56 in)
chord_m: 0.3302             # c
air_density_kgm3: 1.2682    # rho
oswald_efficiency: 0.9      # e

# Table E.1: propulsion (Beard and McLain eq. 4.18)
prop_area_m2: 0.0314        # S_prop
c_prop: 1.0
k_motor: 20.0
k_tp: 0.0
k_omega: 0.0

# Table E.2: longitudinal coefficients
c_l0: 0.09167
c_l_alpha: 3.5016
c_l_q: 2.8932
c_l_delta_e: 0.2724
c_d0: 0.01631
c_d_alpha: 0.2108
c_d_q: 0.0
c_d_delta_e: 0.3045
c_d_p: 0.0254
c_m0: -0.02338
c_m_alpha: -0.5675
c_m_q: -1.3990
c_m_delta_e: -0.3254
m_blend: 50.0               # M, stall blending rate
alpha0_rad: 0.4712          # alpha_0, stall blending point
epsilon: 0.1592

# Table E.2: lateral coefficients (C_Y side force, C_ell rolling, C_n yawing moment)
c_y0: 0.0
c_y_beta: -0.07359
c_y_p: 0.0
c_y_r: 0.0
c_y_delta_a: 0.0
c_y_delta_r: 0.0
c_ell0: 0.0
c_ell_beta: -0.02854
c_ell_p: -0.3209
c_ell_r: 0.03066
c_ell_delta_a: 0.1682
c_ell_delta_r: 0.0
c_n0: 0.0
c_n_beta: 0.00040            # +: two independent transcriptions agree; ~600x weaker than the Aerosonde's
c_n_p: -0.01297
c_n_r: -0.00434
c_n_delta_a: -0.00328
c_n_delta_r: 0.0

# Our choices (see above): actuator limits and airspeed envelope
elevator_limit_deg: 30
aileron_limit_deg: 30
rudder_limit_deg: 0
has_rudder: false
min_airspeed_mps: 12.0
max_airspeed_mps: 20.0
