# The pipeline: a sketch or scene becomes rods (fitting + physics), a simulation, frames and
# a video (render), with typed hand-offs between the stages; model choice from the measured
# speed-accuracy front.
superclothoid_library(pipeline
  SOURCES
    src/animate.cpp
    src/assemble.cpp
    src/model_choice.cpp
  DEPS superclothoid::fitting superclothoid::physics superclothoid::render superclothoid::io)
