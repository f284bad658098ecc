# The dependency rule of docs/architecture.md, checked (test `module_includes`): a module's files
# include headers of itself and of the modules below it only. A header of module M is included as
# "mightysim/M/NAME.hpp"; the headers still in lib/include/mightysim/ (the engine part of lib/
# not split yet) are included as "mightysim/NAME.hpp" and count as module `engine`.
#
#   cmake -DSOURCE_DIR=<repo> -P cmake/check_module_includes.cmake
#
# Each module: its folders, then the modules it may include (itself included). Keep this table,
# the targets' link lines (lib/*/CMakeLists.txt) and docs/architecture.md's module map in step.
cmake_minimum_required(VERSION 3.25)
set(module_names core results engine stats reports apps)
set(core_dirs lib/core)
set(core_allowed core)
set(results_dirs lib/results)
set(results_allowed results core)
set(engine_dirs lib/src lib/include)
set(engine_allowed engine core)
set(stats_dirs stats)
set(stats_allowed stats)
set(reports_dirs reports)
set(reports_allowed reports results stats core)
set(apps_dirs apps)
set(apps_allowed apps reports results stats engine core)

if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_module_includes: pass -DSOURCE_DIR=<repository root>")
endif()
# -DONLY_DIR=DIR -DONLY_MODULE=M checks DIR alone as module M (the test that the check fails).
if(ONLY_DIR)
  set(module_names ${ONLY_MODULE})
  set(${ONLY_MODULE}_dirs ${ONLY_DIR})
endif()

set(violations "")
set(checked 0)
foreach(module IN LISTS module_names)
  foreach(dir IN LISTS ${module}_dirs)
    if(NOT IS_DIRECTORY "${SOURCE_DIR}/${dir}")
      message(FATAL_ERROR "check_module_includes: ${dir} (module ${module}) does not exist")
    endif()
    file(GLOB_RECURSE files "${SOURCE_DIR}/${dir}/*.cpp" "${SOURCE_DIR}/${dir}/*.hpp")
    foreach(file IN LISTS files)
      math(EXPR checked "${checked} + 1")
      file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]mightysim/")
      foreach(line IN LISTS lines)
        string(REGEX MATCH "mightysim/[^\">]+" header "${line}")
        if(header MATCHES "^mightysim/([^/]+)/")
          set(included "${CMAKE_MATCH_1}")
        else()
          set(included engine)
        endif()
        if(NOT included IN_LIST ${module}_allowed)
          file(RELATIVE_PATH rel "${SOURCE_DIR}" "${file}")
          string(APPEND violations "\n  ${rel} (module ${module}) includes ${header} (module ${included}); allowed: ${${module}_allowed}")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()

if(violations)
  message(FATAL_ERROR "module includes break the dependency rule (docs/architecture.md):${violations}")
endif()
message(STATUS "module includes: ${checked} files follow the dependency rule")
