find_package(yaml-cpp REQUIRED)  # Debian 12: libyaml-cpp-dev 0.7, imported target yaml-cpp

add_library(mavoid_io
  gdal_support.cpp dem.cpp footprints.cpp                       # GDAL/OGR
  world_json.cpp atomic_file.cpp output_folder.cpp input_file.cpp  # files written and read
  path_export.cpp                                              # path.json, QGroundControl .plan, KML
  scenario.cpp                                                 # scenario and airframe files (YAML)
  flight_records.cpp                                           # a flight's telemetry, events, summary
  tlog.cpp                                                     # MAVLink telemetry logs (.tlog)
  campaign_records.cpp)                                        # the Theorem V.1 campaign's runs and rates
target_include_directories(mavoid_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_io PUBLIC mavoid_planning mavoid_sim nlohmann_json::nlohmann_json PRIVATE GDAL::GDAL fmt::fmt yaml-cpp)
target_compile_options(mavoid_io PRIVATE ${MAVOID_WARNINGS})

# gdal_io_test writes its own small rasters through GDAL, and reads the real data that
# scripts/fetch-test-data.sh puts in test-data/ (MAVOID_TEST_DATA overrides the folder).
set(MAVOID_TEST_LIBS mavoid_io mavoid_fixtures GDAL::GDAL fmt::fmt)
mavoid_test(io_test gdal_io_test.cpp export_test.cpp input_file_test.cpp campaign_records_test.cpp tlog_test.cpp)
if(TARGET io_test)
  target_compile_definitions(io_test PRIVATE MAVOID_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test-data")
endif()

# flight_io_test: scenario and airframe files, and a flight's records. It reads the shipped
# scenarios/ and airframes/ from the source tree; FlightResults are made by hand, so it does not
# depend on the simulator's behaviour.
set(MAVOID_TEST_LIBS mavoid_io mavoid_fixtures fmt::fmt yaml-cpp)
mavoid_test(flight_io_test flight_io_test.cpp)
if(TARGET flight_io_test)
  target_compile_definitions(flight_io_test PRIVATE MAVOID_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# output_folder_test: what an output folder replaces, refuses and leaves behind.
set(MAVOID_TEST_LIBS mavoid_io nlohmann_json::nlohmann_json)
mavoid_test(output_folder_test output_folder_test.cpp)
