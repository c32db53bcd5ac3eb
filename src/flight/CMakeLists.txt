# The flight software: navigation filter, path manager (kappa-corners), path follower, autopilot
# loops and the reactive planner in the loop with its replanner. It reads the contract's sensor
# readings and writes its commands; it takes parameters (gains among them), never a model of the
# plant, so the same code can fly a simulated aircraft or a real one.
add_library(mavoid_flight
  navigation.cpp autopilot.cpp path_manager.cpp path_follower.cpp
  reactive_guidance.cpp replanner.cpp)
target_include_directories(mavoid_flight PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_flight PUBLIC mavoid_vehicle mavoid_reactive mavoid_planning PRIVATE fmt::fmt)
target_compile_options(mavoid_flight PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_flight fmt::fmt)
mavoid_test(navigation_test navigation_test.cpp flight_computer_test.cpp)
# Its own binary: it replaces the global operator new to count allocations.
mavoid_test(reactive_guidance_test reactive_guidance_test.cpp)
mavoid_test(replanner_test replanner_test.cpp)
