# libFuzzer targets, one per file parser, one for the command line, and two for the MAVLink link
# (the codec, and the simulated vehicle's side of it) (build with clang and
# -DMAVOID_FUZZ=ON; scripts/test.sh runs each briefly on the seed corpus in corpus/, and
# scripts/fuzz-long.sh for minutes each, keeping what it finds in the corpus).
foreach(target fuzz_world_json fuzz_dem fuzz_footprints fuzz_scenario)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mavoid_io GDAL::GDAL)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(fuzz_cli fuzz_cli.cpp)
target_link_libraries(fuzz_cli PRIVATE mavoid_apps)
target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_mavlink fuzz_mavlink.cpp)
target_link_libraries(fuzz_mavlink PRIVATE mavoid_link)
target_link_options(fuzz_mavlink PRIVATE -fsanitize=fuzzer)

# The simulated aircraft's MAVLink side: any contents of the messages it knows.
add_executable(fuzz_vehicle_link fuzz_vehicle_link.cpp)
target_link_libraries(fuzz_vehicle_link PRIVATE mavoid_link_vehicle)
target_link_options(fuzz_vehicle_link PRIVATE -fsanitize=fuzzer)
