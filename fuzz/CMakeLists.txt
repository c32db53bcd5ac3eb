# libFuzzer targets, one per file parser (build with clang and -DMAVOID_FUZZ=ON; scripts/test.sh
# runs each briefly on the seed corpus in corpus/).
foreach(target fuzz_world_json fuzz_dem fuzz_footprints fuzz_scenario)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mavoid_io GDAL::GDAL)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
