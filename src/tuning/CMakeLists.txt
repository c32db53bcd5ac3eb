# The ground's tools that compute the flight software's parameters from an airframe: loop gains
# by successive loop closure, the bank and turn radius the autopilot holds. Its tests close the
# flight software's loops round the simulated aircraft's models.
add_library(mavoid_tuning gains.cpp)
target_include_directories(mavoid_tuning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_tuning PUBLIC mavoid_aircraft mavoid_flight)
target_compile_options(mavoid_tuning PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_tuning fmt::fmt)
mavoid_test(autopilot_test autopilot_test.cpp autopilot_6dof_test.cpp)
mavoid_test(ultrastick_flight_test ultrastick_flight_test.cpp)
