# The ground's work before and after a flight, as a library the command line and a ground
# station share: the world assembled from its sources, a mission made ready for the aircraft,
# and the summary of a flight made ready and flown. No clock, no files written.
add_library(mavoid_ground world_sources.cpp mission.cpp flight_summary.cpp cockpit.cpp)
target_include_directories(mavoid_ground PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_ground PUBLIC mavoid_io mavoid_link PRIVATE fmt::fmt)
target_compile_options(mavoid_ground PRIVATE ${MAVOID_WARNINGS})

# Real data that no one here wrote, loaded as a run loads it (docs/architecture.md, "Real data").
set(MAVOID_TEST_LIBS mavoid_ground fmt::fmt)
mavoid_test(real_data_plan_test real_data_plan_test.cpp)
if(TARGET real_data_plan_test)
  target_compile_definitions(real_data_plan_test PRIVATE MAVOID_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test-data")
endif()
# Reads the rasters a second time through GDAL itself, to check mavoid's terrain against them.
set(MAVOID_TEST_LIBS mavoid_ground GDAL::GDAL fmt::fmt)
mavoid_test(real_terrain_test real_terrain_test.cpp)
if(TARGET real_terrain_test)
  target_compile_definitions(real_terrain_test PRIVATE MAVOID_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test-data")
endif()

# ground_test: world assembly's refusals, and a mission made ready (endpoints, targets, path
# checks, limits beyond the aircraft, towers on the path, the summary).
set(MAVOID_TEST_LIBS mavoid_ground mavoid_fixtures fmt::fmt)
mavoid_test(ground_test world_sources_test.cpp mission_test.cpp)

# cockpit_test: the cockpit's logic against the simulated vehicle, frames both ways.
set(MAVOID_TEST_LIBS mavoid_ground mavoid_link_vehicle mavoid_fixtures fmt::fmt)
mavoid_test(cockpit_test cockpit_test.cpp)
