add_library(mavoid_io
  gdal_support.cpp geodetic.cpp dem.cpp footprints.cpp          # GDAL/OGR and GeographicLib
  world_json.cpp atomic_file.cpp path_export.cpp svg.cpp)      # files written and read
target_include_directories(mavoid_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Debian 12 ships GeographicLib with a find module only, no imported target.
target_include_directories(mavoid_io SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(mavoid_io PUBLIC mavoid_planning nlohmann_json::nlohmann_json
                      ${GeographicLib_LIBRARIES} PRIVATE GDAL::GDAL fmt::fmt)
target_compile_options(mavoid_io PRIVATE ${MAVOID_WARNINGS})

# gdal_io_test writes its own small rasters through GDAL, and reads the real data that
# scripts/fetch-test-data.sh puts in test-data/ (MAVOID_TEST_DATA overrides the folder).
set(MAVOID_TEST_LIBS mavoid_io GDAL::GDAL fmt::fmt)
mavoid_test(io_test gdal_io_test.cpp export_test.cpp)
if(TARGET io_test)
  target_compile_definitions(io_test PRIVATE MAVOID_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test-data")
endif()
