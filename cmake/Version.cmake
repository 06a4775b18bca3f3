# Versions written beside every result: the project's, its git commit and the libraries'.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE FFR_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR FFR_GIT_DESCRIBE STREQUAL "")
  set(FFR_GIT_DESCRIBE "unknown")
endif()
set(FFR_EIGEN_VERSION ${Eigen3_VERSION})
set(FFR_BOX2D_VERSION ${box2d_VERSION})
set(FFR_OMPL_VERSION ${OMPL_VERSION})
set(FFR_NLOPT_VERSION ${NLopt_VERSION})
set(FFR_TORCH_VERSION ${Torch_VERSION})
configure_file(${PROJECT_SOURCE_DIR}/cmake/build_info.hpp.in
               ${PROJECT_BINARY_DIR}/generated/ffr/build_info.hpp @ONLY)
