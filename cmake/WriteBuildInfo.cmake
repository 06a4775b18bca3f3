# Run at build time by the ffr_build_info target (cmake/Version.cmake): writes build_info.hpp
# with the commit checked out now. configure_file rewrites the header only when its text
# changes, so a build on the same commit recompiles nothing.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE FFR_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR FFR_GIT_DESCRIBE STREQUAL "")
  set(FFR_GIT_DESCRIBE "unknown")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/build_info.hpp.in ${OUTPUT} @ONLY)
