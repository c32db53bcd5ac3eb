add_library(mavoid_planning kappa.cpp constraints.cpp rrt.cpp visibility.cpp terrain_legs.cpp)
target_include_directories(mavoid_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_planning PUBLIC mavoid_world PRIVATE fmt::fmt)
target_compile_options(mavoid_planning PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_planning fmt::fmt)
mavoid_test(planning_test kappa_test.cpp rrt_test.cpp visibility_test.cpp terrain_legs_test.cpp)
