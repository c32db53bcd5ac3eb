# Reactive layer (paper §IV): the aircraft-side laser scan scheduler and avoidance planner.
# Bounded memory, no I/O, no heap growth in the loop (docs/architecture.md).
add_library(mavoid_reactive scan_geometry.cpp point_memory.cpp scan_scheduler.cpp avoidance.cpp)
target_include_directories(mavoid_reactive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_reactive PUBLIC mavoid_geometry PRIVATE fmt::fmt)
target_compile_options(mavoid_reactive PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_reactive fmt::fmt)
mavoid_test(reactive_test scan_geometry_test.cpp point_memory_test.cpp scan_scheduler_test.cpp avoidance_test.cpp)
