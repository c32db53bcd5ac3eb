add_library(mavoid_geometry segment.cpp polygon.cpp arc.cpp gimbal.cpp)
target_include_directories(mavoid_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_geometry PUBLIC Eigen3::Eigen)
target_compile_options(mavoid_geometry PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_geometry)
mavoid_test(geometry_test geometry_test.cpp gimbal_test.cpp)
