# One interface target carries the project's warnings and floating-point rules. Bitwise reproducibility
# across thread counts needs no fused multiply-add contraction and no fast-math.
add_library(eyecatch_flags INTERFACE)
add_library(eyecatch::flags ALIAS eyecatch_flags)
target_compile_options(eyecatch_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-unused-parameter
  # GCC 12 reports std::string concatenation as overlapping memcpy (GCC bug 105329): a false positive.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  -ffp-contract=off -fno-fast-math)
target_include_directories(eyecatch_flags INTERFACE ${PROJECT_SOURCE_DIR})

# Sanitizers: for the whole project (third-party libraries stay uninstrumented). Any report aborts, so
# a test that triggers one fails.
if(EYECATCH_SANITIZE)
  set(EYECATCH_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(eyecatch_flags INTERFACE ${EYECATCH_SANITIZER_FLAGS})
  target_link_options(eyecatch_flags INTERFACE ${EYECATCH_SANITIZER_FLAGS})
endif()
if(EYECATCH_FUZZ AND NOT (EYECATCH_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  message(FATAL_ERROR "EYECATCH_FUZZ needs clang and EYECATCH_SANITIZE (the asan preset)")
endif()
target_compile_definitions(eyecatch_flags INTERFACE EIGEN_MPL2_ONLY)

# eyecatch_module(<name> SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Declares the library eyecatch_<name> with its alias eyecatch::<name>.
function(eyecatch_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(eyecatch_${name} STATIC ${M_SOURCES})
  add_library(eyecatch::${name} ALIAS eyecatch_${name})
  target_link_libraries(eyecatch_${name} PUBLIC eyecatch::flags ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
endfunction()
