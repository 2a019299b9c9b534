# Build-speed and warning settings shared by every target.
#
# ccache when present, the gold linker when the compiler accepts it, and one
# function that applies the project's warning flags to its own targets (the
# ANTLR-generated code is compiled without them).

find_program(REVOLVEC_CCACHE ccache)
if(REVOLVEC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${REVOLVEC_CCACHE}")
  set(CMAKE_C_COMPILER_LAUNCHER "${REVOLVEC_CCACHE}")
endif()

include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=gold" REVOLVEC_HAVE_GOLD)
if(REVOLVEC_HAVE_GOLD)
  add_link_options("-fuse-ld=gold")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

function(revolvec_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
    -Wconversion -Wno-sign-conversion -Wimplicit-fallthrough)
endfunction()
