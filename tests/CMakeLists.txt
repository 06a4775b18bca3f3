# One GoogleTest executable per tests/test_*.cpp; ctest runs each test case separately.
# Only test_learn_*, test_dataset* and test_compare* link libtorch, so the rest build and start fast.
include(GoogleTest)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(name MATCHES "^test_(learn|dataset|compare)")
    target_link_libraries(${name} PRIVATE ffr_analysis)
    ffr_use_torch_pch(${name})
  endif()
  if(name MATCHES "^test_plan")
    target_link_libraries(${name} PRIVATE ffr_plan)
  endif()
  target_link_libraries(${name} PRIVATE ffr_render ffr_env GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    FFR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FFR_BINARY="$<TARGET_FILE:ffr>" FFR_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  if(name STREQUAL "test_render")
    target_link_libraries(${name} PRIVATE PkgConfig::CAIRO GIF::GIF)
  endif()
  if(name MATCHES "^test_(cli|mpi|reliability)$")
    add_dependencies(${name} ffr)
  endif()
  ffr_project_target(${name})
  # fontconfig keeps a process-wide font cache that LeakSanitizer reports; nothing of ours.
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()
