# The Aerosonde UAV, for the 6-DOF model (aircraft::Airframe; loaded by io::load_airframe).
# The default 6-DOF airframe: unlike the Zagi it has a rudder and a strong weathercock
# stability (c_n_beta = 0.25), so it holds a banked turn.
#
# Source: R. W. Beard and T. W. McLain, "Small Unmanned Aircraft: Theory and Practice",
# Princeton University Press, 2012, appendix E: the Aerosonde's physical parameters (mass,
# inertia, geometry, propulsion) and aerodynamic coefficients (the airframe of the book's own
# simulation project). These are the same numbers as the built-in aircraft::aerosonde_airframe()
# (aircraft.airframe: aerosonde); flight_io_test checks that the two agree field by field.
#
# Units: SI; alpha0_rad in radians as published; the actuator limits in degrees (*_deg).
# Not from the tables (the book gives none): the actuator limits (+-30 deg on elevator,
# aileron and rudder) and the airspeed envelope (15..75 m/s, where level flight trims: below
# 14.5 m/s no angle of attack short of stall gives the lift, above 75.6 m/s it needs more than
# full throttle; see src/vehicle/airframe.cpp).
name: aerosonde
source: Beard & McLain, Small Unmanned Aircraft (2012), appendix E (Aerosonde UAV)

# Mass and inertia
mass_kg: 13.5
jx_kgm2: 0.8244
jy_kgm2: 1.135
jz_kgm2: 1.759
jxz_kgm2: 0.1204

# Geometry and air
wing_area_m2: 0.55          # S
wingspan_m: 2.8956          # b (9.5 ft)
chord_m: 0.18994            # c
air_density_kgm3: 1.2682    # rho
oswald_efficiency: 0.9      # e

# Propulsion (Beard and McLain eq. 4.18)
prop_area_m2: 0.2027        # S_prop
c_prop: 1.0
k_motor: 80.0
k_tp: 0.0
k_omega: 0.0

# Longitudinal coefficients
c_l0: 0.28
c_l_alpha: 3.45
c_l_q: 0.0
c_l_delta_e: -0.36
c_d0: 0.03
c_d_alpha: 0.30
c_d_q: 0.0
c_d_delta_e: 0.0
c_d_p: 0.0437
c_m0: -0.02338
c_m_alpha: -0.38
c_m_q: -3.6
c_m_delta_e: -0.5
m_blend: 50.0               # M, stall blending rate
alpha0_rad: 0.4712          # alpha_0, stall blending point
epsilon: 0.1592

# Lateral coefficients (C_Y side force, C_ell rolling, C_n yawing moment)
c_y0: 0.0
c_y_beta: -0.98
c_y_p: 0.0
c_y_r: 0.0
c_y_delta_a: 0.0
c_y_delta_r: -0.17
c_ell0: 0.0
c_ell_beta: -0.12
c_ell_p: -0.26
c_ell_r: 0.14
c_ell_delta_a: 0.08
c_ell_delta_r: 0.105
c_n0: 0.0
c_n_beta: 0.25
c_n_p: 0.022
c_n_r: -0.35
c_n_delta_a: 0.06
c_n_delta_r: -0.032

# Our choices (see above): actuator limits and airspeed envelope
elevator_limit_deg: 30
aileron_limit_deg: 30
rudder_limit_deg: 30
has_rudder: true
min_airspeed_mps: 15.0
max_airspeed_mps: 75.0
