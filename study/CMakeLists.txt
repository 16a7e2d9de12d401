# The comparison study behind `superclothoid compare` (docs/results/RESULTS.md): one runner per
# section (swing, statics, stability, fits, the paper's Fig. 1 case), each returning a struct
# of numbers, and a report writer that fills the prose of templates/RESULTS.md.in from them,
# writes the CSV tables, the model-choice data file and the charts (render's Chart).
file(GLOB SUPERCLOTHOID_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# The template is embedded at build time (cmake/embed_text.cmake), so editing the prose needs
# no reconfigure and the tool does not look for the template at run time.
set(SUPERCLOTHOID_RESULTS_TEMPLATE ${CMAKE_CURRENT_SOURCE_DIR}/templates/RESULTS.md.in)
set(SUPERCLOTHOID_RESULTS_TEMPLATE_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/results_template.cpp)
add_custom_command(
  OUTPUT ${SUPERCLOTHOID_RESULTS_TEMPLATE_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SUPERCLOTHOID_RESULTS_TEMPLATE}
          -DOUTPUT=${SUPERCLOTHOID_RESULTS_TEMPLATE_CPP} -DSYMBOL=kResultsTemplate
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${SUPERCLOTHOID_RESULTS_TEMPLATE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding study/templates/RESULTS.md.in"
  VERBATIM)

superclothoid_library(study
  SOURCES ${SUPERCLOTHOID_STUDY_SOURCES} ${SUPERCLOTHOID_RESULTS_TEMPLATE_CPP}
  DEPS superclothoid::geometry superclothoid::fitting superclothoid::physics
       superclothoid::render Threads::Threads)
