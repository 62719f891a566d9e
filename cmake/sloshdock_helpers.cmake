# sloshdock_embed_text(<out.cc> <symbol> <file>): compiles a text data file into the library
# so that installed binaries do not depend on the source tree.
function(sloshdock_embed_text out symbol file)
  file(READ ${file} content)
  set(delim "SLOSHDOCK_EMBED")
  file(WRITE ${out}
    "// Generated from ${file} at configure time; edit the data file, not this one.\n"
    "namespace sloshdock::embedded {\n"
    "extern const char* const ${symbol};\n"
    "const char* const ${symbol} = R\"${delim}(${content})${delim}\";\n"
    "}  // namespace sloshdock::embedded\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endfunction()
