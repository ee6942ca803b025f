# Compile options shared by every package of the ASV stack (included through CFG_EXTRAS).
# Warnings are errors so that a warning can never land; C++14 is what Noetic's gcc 9 and
# Debian 12's gcc 12 both build the same way with PCL 1.10-1.13 and Ceres 1.14-2.1.
if(NOT CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 14)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Werror)
# The cores are shared libraries: without this GCC must assume that any of their exported
# functions may be interposed at load time, so a call between two functions of one library (the
# k-d tree's recursive searches, ICP into the tree) goes through the PLT and is never inlined.
# Nothing of the stack is meant to be interposed; Clang behaves this way by default.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()
# Sanitizer builds (make sanitize) pass ASV_SANITIZE=address,undefined.
if(ASV_SANITIZE)
  add_compile_options(-fsanitize=${ASV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC 12 reports false maybe-uninitialized warnings inside std::regex/std::function once the
  # sanitizers instrument them; they stay warnings here, all others remain errors.
  add_compile_options(-Wno-error=maybe-uninitialized)
  foreach(_kind EXE SHARED MODULE)
    set(CMAKE_${_kind}_LINKER_FLAGS "${CMAKE_${_kind}_LINKER_FLAGS} -fsanitize=${ASV_SANITIZE}")
  endforeach()
endif()

# The sanitizer pass (make sanitize) builds the target asv_sanitized_tests and runs the tests
# labelled `sanitize`: the unit tests of the ROS-free cores, where the memory and arithmetic of the
# stack lives. Process-level tests (bags through whole pipelines) run once, in make test; under
# ASan they would cost CI a second full build of every node for little more coverage.
function(asv_sanitized_gtest target)
  if(NOT TARGET asv_sanitized_tests)
    add_custom_target(asv_sanitized_tests)
  endif()
  add_dependencies(asv_sanitized_tests ${target})
  set_tests_properties(_ctest_${PROJECT_NAME}_gtest_${target} PROPERTIES LABELS sanitize)
endfunction()
