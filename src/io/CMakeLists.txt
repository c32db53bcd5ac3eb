set(MAVOID_IO_SOURCES "")
set(MAVOID_IO_TESTS "")
include(${CMAKE_CURRENT_SOURCE_DIR}/gdal_sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/export_sources.cmake)

add_library(mavoid_io ${MAVOID_IO_SOURCES})
target_include_directories(mavoid_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(mavoid_io SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(mavoid_io PUBLIC mavoid_planning nlohmann_json::nlohmann_json
                      ${GeographicLib_LIBRARIES} PRIVATE GDAL::GDAL fmt::fmt)
target_compile_options(mavoid_io PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_io GDAL::GDAL fmt::fmt)
mavoid_test(io_test ${MAVOID_IO_TESTS})
if(TARGET io_test)
  target_compile_definitions(io_test PRIVATE MAVOID_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test-data")
endif()
