# The simulated aircraft: the models behind one interface (6-DOF rigid body, guidance model),
# airframes, wind, the sensor models and the virtual laser ranger. It produces the contract's
# sensor readings from the true state and takes its commands; it knows nothing of the flight
# software.
add_library(mavoid_aircraft
  airframe.cpp rigid_body.cpp guidance_model.cpp     # aircraft models
  wind.cpp sensors.cpp                               # environment and sensors
  laser.cpp)                                         # the virtual laser ranger
target_include_directories(mavoid_aircraft PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_aircraft PUBLIC mavoid_vehicle mavoid_world PRIVATE fmt::fmt)
target_compile_options(mavoid_aircraft PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_aircraft fmt::fmt)
mavoid_test(rigid_body_test rigid_body_test.cpp)
mavoid_test(wind_sensors_test wind_sensors_test.cpp laser_test.cpp)
