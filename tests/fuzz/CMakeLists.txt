# libFuzzer targets (clang only), included from the top level with
#   if(BLASTSPH_FUZZ) add_subdirectory(tests/fuzz) endif()
# tools/fuzz.sh configures build-fuzz with clang-14, builds and runs them.
# The core sources (BLASTSPH_CORE_SOURCES of the top-level CMakeLists.txt) are compiled again with
# coverage instrumentation and ASan + UBSan (UB aborts, so libFuzzer records it as a crash).
if(TARGET fuzz_checkpoint)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "BLASTSPH_FUZZ needs clang (libFuzzer), this is ${CMAKE_CXX_COMPILER_ID}: fuzzers not built")
  return()
endif()
if(NOT DEFINED BLASTSPH_CORE_SOURCES)
  message(FATAL_ERROR "tests/fuzz must be added from the top-level CMakeLists.txt (BLASTSPH_CORE_SOURCES)")
endif()

set(BLASTSPH_FUZZ_FLAGS
  -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=all
  -fno-omit-frame-pointer
  -g -O1)

set(_fuzz_sources "")
foreach(src IN LISTS BLASTSPH_CORE_SOURCES)
  if(IS_ABSOLUTE "${src}")
    list(APPEND _fuzz_sources "${src}")
  else()
    list(APPEND _fuzz_sources "${PROJECT_SOURCE_DIR}/${src}")
  endif()
endforeach()

add_library(blastsph_core_fuzz STATIC ${_fuzz_sources})
target_include_directories(blastsph_core_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(blastsph_core_fuzz PUBLIC
  Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus)
target_compile_definitions(blastsph_core_fuzz PUBLIC BLASTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(blastsph_core_fuzz PUBLIC ${BLASTSPH_FUZZ_FLAGS})
target_link_options(blastsph_core_fuzz PUBLIC -fsanitize=address,undefined)

foreach(f fuzz_case_reader fuzz_checkpoint)
  add_executable(${f} ${f}.cpp)
  target_link_libraries(${f} PRIVATE blastsph_core_fuzz)
  target_link_options(${f} PRIVATE -fsanitize=fuzzer)
endforeach()
