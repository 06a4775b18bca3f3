# libFuzzer targets (FFR_FUZZ=ON, clang): each feeds one input format that users hand to ffr
# through the same reader the CLI uses. A reader may accept an input or refuse it with
# ffr::Error; a crash, a sanitizer report or any other exception is a finding.
# scripts/fuzz.sh TARGET SECONDS builds one and runs it on its corpus, tests/fuzz/corpus/TARGET.
function(ffr_fuzz_target name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  ffr_project_target(${name})
endfunction()

ffr_fuzz_target(fuzz_shape)
target_link_libraries(fuzz_shape PRIVATE ffr_env)
ffr_fuzz_target(fuzz_episode)
target_link_libraries(fuzz_episode PRIVATE ffr_env)
ffr_fuzz_target(fuzz_settings)
target_link_libraries(fuzz_settings PRIVATE ffr_learn)
ffr_fuzz_target(fuzz_checkpoint)
target_link_libraries(fuzz_checkpoint PRIVATE ffr_learn)
# The dataset reader is compiled in alone, so that the fuzz build need not build the whole
# analysis library (OMPL, cairo, MPI) for two files.
ffr_fuzz_target(fuzz_dataset ${PROJECT_SOURCE_DIR}/src/analysis/dataset.cpp ${PROJECT_SOURCE_DIR}/src/analysis/hdf5_file.cpp)
target_link_libraries(fuzz_dataset PRIVATE ffr_env ${HDF5_C_LIBRARIES})
target_include_directories(fuzz_dataset SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
