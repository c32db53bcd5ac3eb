# The Ultra Stick 25e, for the 6-DOF model (aircraft::Airframe; loaded by io::load_airframe).
# A 1.26 m (49.75 in) span, 1.79 kg electric sport trainer with a conventional tail and rudder:
# the smallest airframe we found with a complete published parameter set that holds a banked
# turn (the paper's aircraft are under 48 in; the Zagi of Beard and McLain is 56 in and cannot
# turn as published, see airframes/zagi.yaml).
#
# Source: University of Minnesota UAV Laboratory, OpenFlight simulation (the UASLab/OpenFlight
# repository), Simulation/Config/UltraStick25e/ParamDef_UltraStick25e.m (2017):
#  - mass, inertia and geometry of their AVL model (inertia sign convention as the book's:
#    J = [Jx 0 -Jxz; 0 Jy 0; -Jxz 0 Jz]);
#  - stability and control derivatives from their AVL runs, per rad, forces in the stability
#    frame and moments in the body frame, rates as p b / 2Va, q c / 2Va, r b / 2Va (the book's
#    form). They tabulate them at 10..40 m/s and -10..10 deg of sideslip; these are the 16 m/s
#    row at zero sideslip (trim alpha 0.11067 rad, elevator -0.14118 rad), the middle of the
#    angles of attack flown at 12..22 m/s;
#  - the APC 12x6E propeller and E-flite Power 25 motor: C_T(J) and C_P(J) polynomials and the
#    motor's shaft power P(delta_t), from the laboratory's wind-tunnel tests of January 2011;
#    the speed limit of 1256 rad/s (12 000 rpm); the +-25 deg surface limits.
# These are the same numbers as the built-in aircraft::ultrastick25e_airframe()
# (aircraft.airframe: ultrastick25e); flight_io_test checks that the two agree field by field.
#
# Derived here, from the source's numbers:
#  - c_l0 and c_m0: the totals at the trim less each derivative times its trim value (AVL
#    trims C_m to zero): c_l0 = 0.3626 - 3.918981 alpha - 0.526720 delta_e;
#  - the aileron derivatives: the source gives each aileron apart (trailing edge down
#    positive); the book's delta_a is the left aileron down and the right up by as much, so
#    each c_*_delta_a is the left derivative minus the right one (lift, drag and pitch cancel);
#  - drag: c_d_p is the source's viscous 0.0434 (which it carries from an earlier model of the
#    aircraft), with AVL's span efficiency 0.7986 in C_L^2 / (pi e AR). The source centres that
#    parabola on C_L at minimum drag, -0.0425 at 16 m/s, and counts the elevator's lift in C_L;
#    the book's form does neither, so at the trim our C_D is 0.0570 against the source's 0.0549
#    (4 % more drag). c_d0 and c_d_alpha,
#    which only the airspeed loop's design uses (a_V1), are that polar's tangent at the trim;
#  - the air density: the source gives none; its propeller data were taken at 102.3 kPa and
#    291.15 K, which is 1.224 kg/m^3.
# Not in the source (AVL is inviscid and linear): the stall. Ours: the book's blending rate
# M = 50 with alpha0 = 0.30 rad (17.2 deg), the edge of the source's data (its lowest speed,
# 10 m/s, trims at 0.308 rad), so that the linear model holds wherever the source tabulates
# it. With alpha0 = 14 deg instead, the hard rolls of an avoidance stalled it (fig10.yaml).
# Left out: the source's 3 deg thrust-line offset, the flaps, and the spin-up of motor and
# propeller (the propeller's speed is where it absorbs the motor's power at each instant).
name: ultrastick25e
source: University of Minnesota UAV Laboratory, OpenFlight, ParamDef_UltraStick25e.m (AVL model at 16 m/s; APC 12x6E / E-flite Power 25 wind-tunnel polynomials, 2011)

# Mass and inertia (AVL model)
mass_kg: 1.793
jx_kgm2: 0.0437912
jy_kgm2: 0.08381
jz_kgm2: 0.119344
jxz_kgm2: -0.000241577

# Geometry and air
wing_area_m2: 0.3093671232  # S
wingspan_m: 1.26365         # b
chord_m: 0.2530602          # c, mean aerodynamic chord
air_density_kgm3: 1.224     # derived (see above)
oswald_efficiency: 0.7986   # AVL span efficiency at 16 m/s

# Propulsion: thrust = rho n^2 D^4 C_T(J), power = rho n^3 D^5 C_P(J), J = Va / (n D), n in
# rev/s where the propeller absorbs P(delta_t). Coefficients in ascending powers (the source
# lists them highest first).
propulsion: propeller_polynomial
propeller:
  diameter_m: 0.3048                               # 2 x 0.1524 m radius
  c_t: [0.0604, 0.1089, -0.896, 1.08, -0.4314]
  c_p: [0.0223, 0.01664, 0.0412, -0.5304, 0.5054]
  motor_power_w: [-4.39, 70.135, 174.46]           # W; at or below zero the motor gives none
  max_speed_rps: 199.89860852342056   # 1256 rad/s

# Longitudinal
c_l0: 0.0032641             # derived
c_l_alpha: 3.918981
c_l_q: 7.982938
c_l_delta_e: 0.526720
c_d0: 0.028876              # derived (airspeed-loop design only)
c_d_alpha: 0.264477         # derived (airspeed-loop design only)
c_d_q: 0.0
c_d_delta_e: 0.0084798
c_d_p: 0.0434
c_m0: 0.0065099             # derived
c_m_alpha: -1.668415
c_m_q: -10.86837
c_m_delta_e: -1.261710
m_blend: 50.0               # ours (the book's)
alpha0_rad: 0.30                  # ours: the edge of the source's data (see above)
epsilon: 0.0                # not used by the model

# Lateral
c_y0: 0.0
c_y_beta: -0.114736
c_y_p: 0.148078
c_y_r: 0.115283
c_y_delta_a: 0.00057296     # derived (left - right)
c_y_delta_r: 0.0998665
c_ell0: 0.0
c_ell_beta: -0.04947
c_ell_p: -0.392379
c_ell_r: 0.098639
c_ell_delta_a: 0.219328     # derived (left - right)
c_ell_delta_r: 0.00085944
c_n0: 0.0
c_n_beta: 0.060357
c_n_p: -0.034644
c_n_r: -0.066558
c_n_delta_a: 0.0043545      # derived (left - right)
c_n_delta_r: -0.0525975

# The source's surface limits
elevator_limit_deg: 25
aileron_limit_deg: 25
rudder_limit_deg: 25
has_rudder: true

# Envelope: where our trim holds level flight (src/vehicle/airframe.cpp)
min_airspeed_mps: 12.0
max_airspeed_mps: 22.0
