# libFuzzer targets for the file loaders (LFD_BUILD_FUZZ=ON, clang only). The
# top-level CMakeLists instruments every library with
# -fsanitize=fuzzer-no-link,address,undefined in that configuration; the
# targets add the libFuzzer driver. Run them with scripts/run_fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LFD_BUILD_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(LFD_FUZZ_TARGETS dataset_load_fuzz policy_load_fuzz checkpoint_load_fuzz)
foreach(t ${LFD_FUZZ_TARGETS})
  add_executable(${t} ${t}.cc)
  target_link_libraries(${t} PRIVATE lfd_data)
  target_compile_options(${t} PRIVATE ${LFD_WARNINGS} -fsanitize=fuzzer,address,undefined)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()

# Random sequences of public calls: the C boundary's sources compiled into the
# target (a shared liblfd would hide its code from the static instrumentation
# the fuzzer needs), over the static libraries.
add_executable(api_sequence_fuzz api_sequence_fuzz.cc ${LFD_CAPI_SOURCES})
target_include_directories(api_sequence_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/include
                           ${CMAKE_SOURCE_DIR}/sdk ${LFD_GEN_DIR})
target_link_libraries(api_sequence_fuzz PRIVATE lfd_learners)
add_dependencies(api_sequence_fuzz lfd_schemas)
target_compile_options(api_sequence_fuzz PRIVATE ${LFD_WARNINGS} -fsanitize=fuzzer,address,undefined)
target_link_options(api_sequence_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(api_sequence_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
list(APPEND LFD_FUZZ_TARGETS api_sequence_fuzz)

# The interop readers (liblfd_interop's static formats library).
if(TARGET lfd_interop_impl)
  foreach(t interop_npz_fuzz interop_csv_fuzz interop_hdf5_fuzz)
    add_executable(${t} ${t}.cc)
    target_link_libraries(${t} PRIVATE lfd_interop_impl)
    target_compile_options(${t} PRIVATE ${LFD_WARNINGS} -fsanitize=fuzzer,address,undefined)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    list(APPEND LFD_FUZZ_TARGETS ${t})
  endforeach()
endif()

# Writes the seed corpora (golden files plus small generated files).
add_executable(lfd_fuzz_seeds fuzz_seeds.cc)
target_link_libraries(lfd_fuzz_seeds PRIVATE lfd_data)
target_compile_options(lfd_fuzz_seeds PRIVATE ${LFD_WARNINGS})
target_link_options(lfd_fuzz_seeds PRIVATE -fsanitize=address,undefined)
set_target_properties(lfd_fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

add_custom_target(lfd_fuzz DEPENDS ${LFD_FUZZ_TARGETS} lfd_fuzz_seeds)
