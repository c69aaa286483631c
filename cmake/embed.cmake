# mloco_embed(<target-library> <symbol> <file>): compiles the text of <file> into <target-library> as
# `mloco::embedded::<symbol>` (a NUL-terminated char array) and `<symbol>_size`, declared in the
# generated header "embedded_<symbol>.hpp".
function(mloco_embed library symbol file)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_${symbol}.cpp)
  set(header ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_${symbol}.hpp)
  add_custom_command(
    OUTPUT ${out} ${header}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${file} -DOUTPUT=${out} -DSYMBOL=${symbol} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_file.cmake
    DEPENDS ${file} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_file.cmake
    COMMENT "Embedding ${file}")
  target_sources(${library} PRIVATE ${out} ${header})
endfunction()
