# Rendering: Cairo 2D (text with Pango) and OSMesa OpenGL off-screen renderers, PNG/SVG/PDF frames, charts,
# pictures of fits, video through the ffmpeg command.
find_package(PkgConfig REQUIRED)
pkg_check_modules(cairo REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(osmesa REQUIRED IMPORTED_TARGET osmesa)  # only OSMesa, never libGL
pkg_check_modules(libpng REQUIRED IMPORTED_TARGET libpng)  # reading PNGs
# Writing PNG frames (png_encode.cpp): Debian's libdeflate-dev (scripts/setup).
pkg_check_modules(libdeflate REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(libjpeg REQUIRED IMPORTED_TARGET libjpeg)  # photographs (photo.h)
pkg_check_modules(pangocairo REQUIRED IMPORTED_TARGET pangocairo)  # text of drawings

superclothoid_library(render
  SOURCES
    src/trajectory.cpp
    src/render_options.cpp
    src/image.cpp
    src/png_encode.cpp
    src/frame_drawing.cpp
    src/cairo_renderer.cpp
    src/gl_renderer.cpp
    src/photo.cpp
    src/sequence.cpp
    src/chart.cpp
    src/plot_fits.cpp
  DEPS superclothoid::geometry Threads::Threads
  PRIVATE_DEPS PkgConfig::cairo PkgConfig::pangocairo PkgConfig::osmesa PkgConfig::libpng PkgConfig::libdeflate
    PkgConfig::libjpeg)
