# cmake -DINPUT=file -DOUTPUT=file.cpp -DSYMBOL=name -P embed_text.cmake
# Writes a C++ source defining `const std::string_view sc::study::<SYMBOL>` with the text of
# INPUT as a raw string literal (readable in the generated file, no escaping needed).
foreach(var INPUT OUTPUT SYMBOL)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "embed_text.cmake: -D${var}=... is required")
  endif()
endforeach()
file(READ "${INPUT}" text)
set(delimiter "sc_text")
string(FIND "${text}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT}: contains the raw-string delimiter )${delimiter}\"")
endif()
# ISO C++ only promises string literals up to 65536 characters (GCC's -Woverlength-strings).
string(LENGTH "${text}" length)
if(length GREATER 65000)
  message(FATAL_ERROR "${INPUT}: ${length} characters, too long for one string literal")
endif()
file(WRITE "${OUTPUT}"
  "// Generated from ${INPUT} by embed_text.cmake. Do not edit.\n"
  "#include <string_view>\n\n"
  "namespace sc::study {\n"
  "extern const std::string_view ${SYMBOL};\n"
  "const std::string_view ${SYMBOL} = R\"${delimiter}(${text})${delimiter}\";\n"
  "}  // namespace sc::study\n")
