# One GoogleTest executable per tests/test_*.cpp; ctest runs each test case separately.
include(GoogleTest)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ffr_analysis GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    FFR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FFR_BINARY="$<TARGET_FILE:ffr>")
  add_dependencies(${name} ffr)
  ffr_project_target(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
