# asv_workspace_program(<var> <program> <package>)
# Path of an executable of another package of this stack, for tests that run it as a command:
# a generator expression when the target is built in this workspace (the test then also depends
# on it), else the program in that package's devel or install space (lib/<package>/<program>).
# <var> ends in -NOTFOUND when neither exists, so that `if(<var>)` tells.
function(asv_workspace_program var program package)
  if(TARGET ${program})
    set(${var} "$<TARGET_FILE:${program}>" PARENT_SCOPE)
    return()
  endif()
  find_program(ASV_PROGRAM_${program} ${program}
    PATHS ${${package}_PREFIX}/lib/${package} NO_DEFAULT_PATH)
  set(${var} "${ASV_PROGRAM_${program}}" PARENT_SCOPE)
endfunction()
