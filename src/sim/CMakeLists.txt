# Simulation layer: the fixed-step loop that wires world, wind, sensors, aircraft and autopilot.
add_library(mavoid_sim simulation.cpp theorem_campaign.cpp city_campaign.cpp tracking_trial.cpp popup_campaign.cpp
            statistics.cpp)
target_include_directories(mavoid_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_sim PUBLIC mavoid_tuning PRIVATE fmt::fmt)
target_compile_options(mavoid_sim PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_sim fmt::fmt)
mavoid_test(sim_test simulation_test.cpp reactive_flight_test.cpp theorem_campaign_test.cpp tracking_trial_test.cpp
           popup_campaign_test.cpp live_simulation_test.cpp statistics_test.cpp)
