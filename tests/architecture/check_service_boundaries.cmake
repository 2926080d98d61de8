# No service includes another service's code (shared/design/ARCHITECTURE.md, "Layers"; docs/decisions.md).
#   cmake -DROOT=<source tree> -P check_service_boundaries.cmake
# Fails if a file under ROOT/services/<A>/ includes a header that lives under ROOT/services/<B>/ (B != A), or a
# CMake file under services/<A>/ links a target defined under services/<B>/ or names a path in services/<B>/.
# Shared code belongs in common/ (or idl/).
cmake_minimum_required(VERSION 3.20)
if(NOT ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source tree> -P ${CMAKE_CURRENT_LIST_FILE}")
endif()
get_filename_component(ROOT "${ROOT}" ABSOLUTE)

# Known violations that are other work in progress: "<file relative to ROOT>|<include or linked target>".
# Delete an entry when its fix lands (the check warns about entries that no longer match).
set(ALLOWED
  # Issue 9: the CLI's model calibration still builds the plant's device model; the device model moves to
  # common/ in another branch of issue 9, which deletes these three entries.
  "services/cli/model_calibration.cpp|rotamag/plant/device_model.h"
  "services/cli/model_calibration.cpp|rotamag/plant/plant_config.h"
  "services/cli/CMakeLists.txt|rotamag_plant"
)

set(violations "")
set(allowed_hits "")
function(report file what detail)
  if("${file}|${what}" IN_LIST ALLOWED)
    set(allowed_hits ${allowed_hits} "${file}|${what}" PARENT_SCOPE)
  else()
    set(violations ${violations} "${file}: ${what} (${detail})" PARENT_SCOPE)
  endif()
endfunction()

# Variable key for a path (variable names keep to a safe alphabet).
macro(path_key out prefix path)
  string(REGEX REPLACE "[^A-Za-z0-9_./+-]" "_" ${out} "${path}")
  set(${out} "${prefix}${${out}}")
endmacro()

# The service folders, and for every header in them each path tail it can be included by
# (services/plant_sim/lib/rotamag/plant/x.h: x.h, plant/x.h, rotamag/plant/x.h, lib/rotamag/plant/x.h).
file(GLOB entries LIST_DIRECTORIES true "${ROOT}/services/*")
set(services "")
foreach(e ${entries})
  if(IS_DIRECTORY "${e}")
    get_filename_component(name "${e}" NAME)
    list(APPEND services "${name}")
  endif()
endforeach()

foreach(svc ${services})
  file(GLOB_RECURSE headers RELATIVE "${ROOT}/services/${svc}" "${ROOT}/services/${svc}/*.h"
       "${ROOT}/services/${svc}/*.hpp")
  foreach(h ${headers})
    set(tail "${h}")
    while(NOT tail STREQUAL "")
      path_key(key "HDR_" "${tail}")
      if(NOT "${svc}" IN_LIST ${key})
        list(APPEND ${key} "${svc}")
        set(${key}_at_${svc} "services/${svc}/${h}")
      endif()
      string(FIND "${tail}" "/" slash)  # (REGEX REPLACE "^[^/]*/" would strip every component)
      if(slash GREATER -1)
        math(EXPR slash "${slash} + 1")
        string(SUBSTRING "${tail}" ${slash} -1 tail)
      else()
        set(tail "")
      endif()
    endwhile()
  endforeach()
endforeach()

# Includes.
set(n_files 0)
set(n_includes 0)
foreach(svc ${services})
  file(GLOB_RECURSE sources RELATIVE "${ROOT}" "${ROOT}/services/${svc}/*.h" "${ROOT}/services/${svc}/*.hpp"
       "${ROOT}/services/${svc}/*.cpp" "${ROOT}/services/${svc}/*.cc" "${ROOT}/services/${svc}/*.cxx")
  foreach(src ${sources})
    math(EXPR n_files "${n_files} + 1")
    file(STRINGS "${ROOT}/${src}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<][^\">]+[\">]")
    get_filename_component(dir "${ROOT}/${src}" DIRECTORY)
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]([^\">]+)[\">].*$" "\\1" inc "${line}")
      math(EXPR n_includes "${n_includes} + 1")
      # Beside the including file first (also catches "../<other service>/x.h").
      if(EXISTS "${dir}/${inc}" AND NOT IS_DIRECTORY "${dir}/${inc}")
        get_filename_component(target "${dir}/${inc}" REALPATH)
        get_filename_component(root_real "${ROOT}" REALPATH)
        file(RELATIVE_PATH rel "${root_real}" "${target}")
        if(rel MATCHES "^services/([^/]+)/" AND NOT CMAKE_MATCH_1 STREQUAL svc)
          report("${src}" "${inc}" "lives in ${rel}")
        endif()
        continue()
      endif()
      path_key(key "HDR_" "${inc}")
      if(NOT DEFINED ${key} OR "${svc}" IN_LIST ${key})
        continue()  # not a service header (std, third party, common/, idl/), or this service's own
      endif()
      list(GET ${key} 0 owner)
      report("${src}" "${inc}" "lives in ${${key}_at_${owner}}")
    endforeach()
  endforeach()
endforeach()

# CMake: targets each service defines, then what its CMake files link and which paths they name.
foreach(pass define link)
  foreach(svc ${services})
    file(GLOB_RECURSE cmake_files RELATIVE "${ROOT}" "${ROOT}/services/${svc}/CMakeLists.txt"
         "${ROOT}/services/${svc}/*.cmake")
    foreach(cf ${cmake_files})
      file(READ "${ROOT}/${cf}" text)
      string(REGEX REPLACE "#[^\n]*" "" text "${text}")
      if(pass STREQUAL "define")
        string(REGEX MATCHALL "add_(library|executable)[ \t\r\n]*\\([ \t\r\n]*[A-Za-z0-9_.+-]+" defs "${text}")
        foreach(d ${defs})
          string(REGEX REPLACE "^.*\\([ \t\r\n]*" "" t "${d}")
          set(TGT_${t} "${svc}")
        endforeach()
        continue()
      endif()
      string(REGEX MATCHALL "target_link_libraries[ \t\r\n]*\\([^)]*\\)" calls "${text}")
      foreach(call ${calls})
        string(REGEX REPLACE "^target_link_libraries[ \t\r\n]*\\(|\\)$" "" args "${call}")
        string(REGEX REPLACE "[ \t\r\n]+" ";" args "${args}")
        foreach(a ${args})
          if(DEFINED TGT_${a} AND NOT TGT_${a} STREQUAL svc)
            report("${cf}" "${a}" "a target of services/${TGT_${a}}")
          endif()
        endforeach()
      endforeach()
      foreach(other ${services})
        if(NOT other STREQUAL svc AND (text MATCHES "services/${other}/" OR text MATCHES "\\.\\./${other}[/\"\r\n\t )]"))
          report("${cf}" "services/${other}/" "a path in another service")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()

foreach(a ${ALLOWED})
  string(REGEX REPLACE "\\|.*$" "" f "${a}")
  if(a IN_LIST allowed_hits)
    message(STATUS "allowed (listed in this script): ${a}")
  elseif(EXISTS "${ROOT}/${f}")
    message(WARNING "allow-list entry no longer needed, delete it from ${CMAKE_CURRENT_LIST_FILE}: ${a}")
  endif()
endforeach()

list(LENGTH violations n)
if(n GREATER 0)
  string(REPLACE ";" "\n  " listing "${violations}")
  message(FATAL_ERROR "service boundaries: found ${n} violation(s); no service includes or links another "
                      "service's code, shared code goes to common/:\n  ${listing}")
endif()
message(STATUS "service boundaries: ${n_files} files, ${n_includes} includes in ${ROOT}/services: no violation")
