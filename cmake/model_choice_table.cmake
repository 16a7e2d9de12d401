# cmake -DINPUT=model_choice.json -DOUTPUT=model_choice_table.inc -P model_choice_table.cmake
#
# Turns the front the comparison study measured (model_choice.json, described in
# study/include/superclothoid/study/model_front.h) into the C++ table that
# pipeline/src/model_choice.cpp compiles in: kFrontTimeStep and the rows of kFront.
#
# A CMake script rather than a generator program: string(JSON) (CMake >= 3.19) reads the file
# strictly, nothing has to be compiled and run for the host before the tool builds (so
# cross and sanitizer builds need nothing special), and a bad file stops the build with a
# message naming the file and the field.
foreach(var INPUT OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "model_choice_table.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT EXISTS "${INPUT}")
  message(FATAL_ERROR "${INPUT}: missing (write it with `superclothoid compare -o DIR`)")
endif()
file(READ "${INPUT}" json)

# get(<var> <json path...>): the value at the path, or a fatal error naming it.
macro(get var)
  string(JSON ${var} ERROR_VARIABLE error GET "${json}" ${ARGN})
  if(error)
    string(REPLACE ";" "." where "${ARGN}")
    message(FATAL_ERROR "${INPUT}: ${where}: ${error}")
  endif()
endmacro()

function(require_number value where)
  if(NOT value MATCHES "^-?[0-9]+(\\.[0-9]+)?([eE][-+]?[0-9]+)?$")
    message(FATAL_ERROR "${INPUT}: ${where}: \"${value}\" is not a number")
  endif()
endfunction()

get(time_step time_step_s)
require_number("${time_step}" "time_step_s")
get(generated_by generated_by)
string(JSON count ERROR_VARIABLE error LENGTH "${json}" front)
if(error OR count EQUAL 0)
  message(FATAL_ERROR "${INPUT}: front: an array of at least one point is required ${error}")
endif()

set(rows "")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  get(model front ${i} model)
  get(elements front ${i} elements)
  get(error_over_L front ${i} rms_error_over_L)
  get(cost front ${i} cpu_per_simulated_s)
  if(model STREQUAL "super-clothoid")
    set(enum SuperClothoid)
  elseif(model STREQUAL "super-circle")
    set(enum SuperCircle)
  elseif(model STREQUAL "rigid-chain")
    set(enum RigidChain)
  else()
    message(FATAL_ERROR "${INPUT}: front.${i}.model: \"${model}\" is not super-clothoid, "
                        "super-circle or rigid-chain")
  endif()
  if(NOT elements MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "${INPUT}: front.${i}.elements: \"${elements}\" is not a count >= 1")
  endif()
  require_number("${error_over_L}" "front.${i}.rms_error_over_L")
  require_number("${cost}" "front.${i}.cpu_per_simulated_s")
  string(APPEND rows "    {RodModel::${enum}, ${elements}, ${error_over_L}, ${cost}},\n")
endforeach()

file(WRITE "${OUTPUT}"
  "// Generated from ${INPUT} (written by `${generated_by}`)\n"
  "// by cmake/model_choice_table.cmake. Do not edit.\n"
  "constexpr double kFrontTimeStep = ${time_step};\n"
  "const FrontPoint kFront[] = {\n"
  "${rows}"
  "};\n")
