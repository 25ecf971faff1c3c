// Embedding a file's bytes into the library at build time (`.incbin`), so programs need no asset path
// at run time. In one .cpp: IMUPOSER_EMBED_FILE(symbol, PATH_MACRO) at namespace scope, then
// IMUPOSER_EMBEDDED_BYTES(symbol) gives a std::span<const std::uint8_t>; the path macro comes from
// cmake/EmbedFile.cmake and may be undefined (then the span is empty).
#pragma once
#include <cstdint>
#include <span>

#define IMUPOSER_EMBED_FILE_ASM(symbol, path)     \
  __asm__(                                        \
      ".section .rodata\n"                        \
      ".global " #symbol                          \
      "_begin\n"                                  \
      ".global " #symbol                          \
      "_end\n"                                    \
      ".balign 16\n" #symbol                      \
      "_begin:\n"                                 \
      ".incbin \"" path "\"\n" #symbol            \
      "_end:\n"                                   \
      ".previous\n");                             \
  extern "C" const std::uint8_t symbol##_begin[]; \
  extern "C" const std::uint8_t symbol##_end[];
#define IMUPOSER_EMBEDDED_SPAN(symbol) \
  std::span<const std::uint8_t>(symbol##_begin, static_cast<std::size_t>(symbol##_end - symbol##_begin))
