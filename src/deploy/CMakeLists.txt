# The on-board inference header (policy_file.hpp): header-only, C++17, the standard library only.
add_library(ffr_deploy INTERFACE)
target_include_directories(ffr_deploy INTERFACE ${PROJECT_SOURCE_DIR}/src)
# Compiled once as C++17 with the project's warnings, so the header stays valid for the
# older toolchains of embedded targets.
add_library(ffr_deploy_cxx17 OBJECT cxx17_check.cpp)
target_link_libraries(ffr_deploy_cxx17 PRIVATE ffr_deploy)
set_target_properties(ffr_deploy_cxx17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
ffr_project_target(ffr_deploy_cxx17)
