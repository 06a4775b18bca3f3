# Versions written beside every result: the project's, its git commit and the libraries'.
# The libraries' versions are known when CMake configures; the commit is read on every build
# (cmake/WriteBuildInfo.cmake), because an incremental build after a new commit would
# otherwise write the commit of the last configure beside its results.
set(ffr_build_info_header ${PROJECT_BINARY_DIR}/generated/ffr/build_info.hpp)
add_custom_target(ffr_build_info
  COMMAND ${CMAKE_COMMAND}
          -DPROJECT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${ffr_build_info_header}
          -DPROJECT_VERSION=${PROJECT_VERSION}
          -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
          -DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}
          -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION}
          -DFFR_EIGEN_VERSION=${Eigen3_VERSION}
          -DFFR_BOX2D_VERSION=${box2d_VERSION}
          -DFFR_OMPL_VERSION=${OMPL_VERSION}
          -DFFR_NLOPT_VERSION=${NLopt_VERSION}
          -DFFR_TORCH_VERSION=${Torch_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${ffr_build_info_header}
  COMMENT "Reading the git commit for build_info.hpp"
  VERBATIM)
