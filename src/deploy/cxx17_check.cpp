// Compiles policy_file.hpp as C++17 (src/deploy/CMakeLists.txt); nothing to run.
#include "deploy/policy_file.hpp"
