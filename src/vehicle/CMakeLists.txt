# Vehicle layer: aircraft models, wind, sensors, and the autopilot that flies them.
add_library(mavoid_vehicle
  airframe.cpp rigid_body.cpp guidance_model.cpp     # aircraft models
  wind.cpp sensors.cpp                               # environment and sensors (simulated)
  laser.cpp                                          # the virtual laser ranger (simulated)
  navigation.cpp autopilot.cpp path_manager.cpp path_follower.cpp  # flight code
  reactive_guidance.cpp replanner.cpp)               # the reactive planner in the loop
target_include_directories(mavoid_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_vehicle PUBLIC mavoid_reactive mavoid_planning PRIVATE fmt::fmt)
target_compile_options(mavoid_vehicle PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_vehicle fmt::fmt)
mavoid_test(rigid_body_test rigid_body_test.cpp)
mavoid_test(wind_sensors_test wind_sensors_test.cpp laser_test.cpp)
mavoid_test(autopilot_test autopilot_test.cpp autopilot_6dof_test.cpp)
mavoid_test(ultrastick_flight_test ultrastick_flight_test.cpp)
# Its own binary: it replaces the global operator new to count allocations.
mavoid_test(reactive_guidance_test reactive_guidance_test.cpp)
mavoid_test(replanner_test replanner_test.cpp)
