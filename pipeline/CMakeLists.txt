# The pipeline: a sketch or scene becomes rods (fitting + physics), a simulation, frames and
# a video (render), with typed hand-offs between the stages; model choice from the measured
# speed-accuracy front.
superclothoid_library(pipeline
  SOURCES
    src/animate.cpp
    src/assemble.cpp
    src/drawing.cpp
    src/model_choice.cpp
    src/photo.cpp
  DEPS superclothoid::fitting superclothoid::physics superclothoid::render superclothoid::io)

# The model-choice table (src/model_choice.cpp) is generated into the build tree from the
# front the comparison study measured, model_choice.json, at build time: re-running
# `superclothoid compare -o docs/results` and building updates it, with no reconfigure.
set(SUPERCLOTHOID_MODEL_FRONT ${PROJECT_SOURCE_DIR}/docs/results/model_choice.json CACHE FILEPATH
    "Measured front (model_choice.json, written by superclothoid compare) for chooseModel")
set(SUPERCLOTHOID_MODEL_CHOICE_TABLE ${CMAKE_BINARY_DIR}/generated/model_choice_table.inc)
add_custom_command(
  OUTPUT ${SUPERCLOTHOID_MODEL_CHOICE_TABLE}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SUPERCLOTHOID_MODEL_FRONT}
          -DOUTPUT=${SUPERCLOTHOID_MODEL_CHOICE_TABLE}
          -P ${PROJECT_SOURCE_DIR}/cmake/model_choice_table.cmake
  DEPENDS ${SUPERCLOTHOID_MODEL_FRONT} ${PROJECT_SOURCE_DIR}/cmake/model_choice_table.cmake
  COMMENT "Generating the model-choice table from ${SUPERCLOTHOID_MODEL_FRONT}"
  VERBATIM)
target_sources(superclothoid_pipeline PRIVATE ${SUPERCLOTHOID_MODEL_CHOICE_TABLE})
target_include_directories(superclothoid_pipeline PRIVATE ${CMAKE_BINARY_DIR}/generated)
