# imuposer_embed_file(SOURCE DEFINE FILE): when FILE exists, compiles SOURCE with DEFINE="FILE" (for
# include/imuposer/core/embedded_file.h's .incbin) and rebuilds it when FILE changes; otherwise says so.
function(imuposer_embed_file source define file)
  if(EXISTS "${file}")
    set_source_files_properties(${source} PROPERTIES
      COMPILE_DEFINITIONS "${define}=\"${file}\""
      OBJECT_DEPENDS "${file}")
  else()
    message(STATUS "No ${file}: building without it embedded")
  endif()
endfunction()
