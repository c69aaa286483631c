# mloco_embed(<target-library> <symbol> <file>): compiles the text of <file> into <target-library> as
# `extern const char* const <symbol>` (declared in core/embedded.hpp style headers by the caller).
function(mloco_embed library symbol file)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_${symbol}.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${file} -DOUTPUT=${out} -DSYMBOL=${symbol} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_file.cmake
    DEPENDS ${file} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_file.cmake
    COMMENT "Embedding ${file}")
  target_sources(${library} PRIVATE ${out})
endfunction()
