# ABI tests (ctest label "abi"): the public header as C99, C11 and C++17 hosts see it, the
# frozen struct and function-table layout, versions, the exported symbol list, abidiff
# against the committed baseline, and the sample hosts of samples/ (label "samples").
#
# Deliberate ABI changes: scripts/update_abi_manifest.sh rewrites liblfd.symbols and
# liblfd.abi from a build; review and commit them with the change.

find_program(LFD_PYTHON3 python3 HINTS /usr/bin REQUIRED)
find_program(LFD_ABIDIFF abidiff)
set(LFD_ABI_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# abidiff compares types, so the C ABI translation units carry DWARF even in release
# builds (only sdk/capi/*.cc; the static libraries stay without -g).
target_compile_options(lfd PRIVATE -g)

set(LFD_ABI_STRICT_FLAGS -Wall -Wextra -Werror -pedantic)

function(lfd_abi_test name)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "abi" TIMEOUT 120)
endfunction()

# ---- The header as C99 and C11 (one source, two standards) and as C++17.
foreach(std 99 11)
  add_executable(abi_header_c${std} header_c.c)
  set_target_properties(abi_header_c${std} PROPERTIES
    C_STANDARD ${std} C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(abi_header_c${std} PRIVATE ${LFD_ABI_STRICT_FLAGS})
  target_include_directories(abi_header_c${std} PRIVATE ${LFD_ABI_DIR})
  target_link_libraries(abi_header_c${std} PRIVATE lfd)
  lfd_abi_test(abi.header_c${std} abi_header_c${std})
endforeach()

add_executable(abi_header_cxx17 header_cxx17.cc)
set_target_properties(abi_header_cxx17 PROPERTIES
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(abi_header_cxx17 PRIVATE ${LFD_ABI_STRICT_FLAGS})
target_include_directories(abi_header_cxx17 PRIVATE ${LFD_ABI_DIR})
target_link_libraries(abi_header_cxx17 PRIVATE lfd)
lfd_abi_test(abi.header_cxx17 abi_header_cxx17)

# ---- Versions and the function table.
add_executable(abi_version_test version_test.c)
set_target_properties(abi_version_test PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(abi_version_test PRIVATE ${LFD_ABI_STRICT_FLAGS})
target_compile_definitions(abi_version_test PRIVATE
  LFD_PROJECT_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  LFD_PROJECT_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  LFD_PROJECT_VERSION_PATCH=${PROJECT_VERSION_PATCH})
target_link_libraries(abi_version_test PRIVATE lfd)
lfd_abi_test(abi.version abi_version_test)

add_executable(abi_api_table_test api_table_test.c)
set_target_properties(abi_api_table_test PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(abi_api_table_test PRIVATE ${LFD_ABI_STRICT_FLAGS})
target_include_directories(abi_api_table_test PRIVATE ${LFD_ABI_DIR})
target_link_libraries(abi_api_table_test PRIVATE lfd)
lfd_abi_test(abi.api_table abi_api_table_test)

# ---- Exported symbols == manifest == lfd.h; SONAME; no exit/abort/printing imports.
lfd_abi_test(abi.exports ${LFD_PYTHON3} ${LFD_ABI_DIR}/check_exports.py
  --lib $<TARGET_FILE:lfd> --manifest ${LFD_ABI_DIR}/liblfd.symbols
  --header ${CMAKE_SOURCE_DIR}/include/lfd/lfd.h --objects ${CMAKE_BINARY_DIR}/CMakeFiles
  --build-type "$<CONFIG>")

# ---- liblfd_runtime.so: exactly the header's runtime calls; SONAME; no exit/abort/printing.
lfd_abi_test(abi.runtime_exports ${LFD_PYTHON3} ${LFD_ABI_DIR}/check_exports.py --runtime
  --lib $<TARGET_FILE:lfd_runtime> --manifest ${LFD_ABI_DIR}/liblfd_runtime.symbols
  --header ${CMAKE_SOURCE_DIR}/include/lfd/lfd.h --objects ${CMAKE_BINARY_DIR}/CMakeFiles
  --build-type "$<CONFIG>")

# ---- The same policies act bit for bit alike through liblfd and liblfd_runtime.
add_executable(abi_runtime_test runtime_test.c)
target_include_directories(abi_runtime_test PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(abi_runtime_test PRIVATE ${CMAKE_DL_LIBS} m Threads::Threads)
add_dependencies(abi_runtime_test lfd lfd_runtime)
lfd_abi_test(abi.runtime_acts_as_liblfd abi_runtime_test $<TARGET_FILE:lfd>
  $<TARGET_FILE:lfd_runtime>)
# It also acts on one runtime policy from several threads: a threads test too, and the
# longest of them under TSan (it trains through liblfd), so it starts first (COST).
set_tests_properties(abi.runtime_acts_as_liblfd PROPERTIES LABELS "abi;threads" COST 1000)

# ---- abidiff against the released baselines (1.0, 1.1) and the current one:
# additions only (new functions, members appended to versioned structs).
if(LFD_ABIDIFF)
  lfd_abi_test(abi.abidiff ${LFD_PYTHON3} ${LFD_ABI_DIR}/check_abidiff.py
    --baseline ${LFD_ABI_DIR}/liblfd-1.0.abi --baseline ${LFD_ABI_DIR}/liblfd-1.1.abi
    --baseline ${LFD_ABI_DIR}/liblfd.abi --lib $<TARGET_FILE:lfd> --abidiff ${LFD_ABIDIFF})
else()
  # A missing tool fails the test rather than skipping it.
  add_test(NAME abi.abidiff COMMAND sh -c "echo 'abidiff not found: apt-get install abigail-tools' >&2; exit 1")
endif()

lfd_abi_test(abi.abidiff_verdict ${LFD_PYTHON3} ${LFD_ABI_DIR}/check_abidiff_test.py)

# ---- A host built against the 1.0 header (tests/abi/v1_0/include, frozen) with
# its 1.0 struct sizes, against today's library.
add_executable(abi_v1_0_structs_test v1_0_structs_test.c)
target_include_directories(abi_v1_0_structs_test BEFORE PRIVATE ${LFD_ABI_DIR}/v1_0/include)
target_link_libraries(abi_v1_0_structs_test PRIVATE lfd)
set_target_properties(abi_v1_0_structs_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
target_compile_options(abi_v1_0_structs_test PRIVATE -Wall -Wextra -Werror)
lfd_abi_test(abi.v1_0_structs abi_v1_0_structs_test)

# ---- Everything that lists the calls matches lfd.h (scripts/gen_api.py).
lfd_abi_test(abi.api_generated ${LFD_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/gen_api.py --check)

# ---- The sample hosts (samples/*.c, built by samples/CMakeLists.txt): record
# demonstrations and train in one process, then load the policy in another that only
# dlopens the library; and refusals of libraries a host must not use.
if(TARGET sample_mujoco_host)
  add_test(NAME samples.mujoco_host COMMAND sample_mujoco_host)
  set_tests_properties(samples.mujoco_host PROPERTIES LABELS "samples;mujoco" TIMEOUT 120)
endif()
if(TARGET sample_bullet_host)
  add_test(NAME samples.bullet_host COMMAND sample_bullet_host)
  set_tests_properties(samples.bullet_host PROPERTIES LABELS "samples;bullet" TIMEOUT 120)
endif()
if(TARGET sample_record_and_clone AND TARGET sample_dlopen_host)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/samples_out)
  set(lib ${CMAKE_BINARY_DIR}/lib/liblfd.so.${PROJECT_VERSION_MAJOR})
  set(expect sh ${LFD_ABI_DIR}/expect_exit.sh)

  add_test(NAME samples.prepare COMMAND sh -c "rm -rf '${out}' && mkdir -p '${out}'")
  set_tests_properties(samples.prepare PROPERTIES FIXTURES_SETUP samples_dir LABELS "abi;samples")

  add_test(NAME samples.record_and_clone
    COMMAND sample_record_and_clone ${out}/policy.lfdp ${out}/demos.lfdd)
  set_tests_properties(samples.record_and_clone PROPERTIES
    FIXTURES_REQUIRED samples_dir FIXTURES_SETUP samples_policy
    LABELS "abi;samples" TIMEOUT 600)

  # Synthetic observations, library found through LFD_LIBRARY.
  # The same two samples built from the 1.0 header (samples/CMakeLists.txt).
  add_test(NAME samples.record_and_clone_v1_0
    COMMAND sample_record_and_clone_v1_0 ${out}/policy_v1_0.lfdp ${out}/demos_v1_0.lfdd)
  set_tests_properties(samples.record_and_clone_v1_0 PROPERTIES
    FIXTURES_REQUIRED samples_dir FIXTURES_SETUP samples_policy_v1_0
    LABELS "abi;samples" TIMEOUT 600)
  add_test(NAME samples.dlopen_host_v1_0
    COMMAND sample_dlopen_host_v1_0 --steps 200 ${out}/policy_v1_0.lfdp)
  set_tests_properties(samples.dlopen_host_v1_0 PROPERTIES
    ENVIRONMENT "LFD_LIBRARY=${lib}" FIXTURES_REQUIRED samples_policy_v1_0
    PASS_REGULAR_EXPRESSION "dlopen_host: OK" LABELS "abi;samples" TIMEOUT 120)

  add_test(NAME samples.dlopen_host COMMAND sample_dlopen_host --steps 200 ${out}/policy.lfdp)
  set_tests_properties(samples.dlopen_host PROPERTIES
    ENVIRONMENT "LFD_LIBRARY=${lib}" FIXTURES_REQUIRED samples_policy
    PASS_REGULAR_EXPRESSION "dlopen_host: OK" LABELS "abi;samples" TIMEOUT 120)
  # In a built-in env created through the table, with the default SONAME found on the
  # library search path. (LD_LIBRARY_PATH rather than the executable's RUNPATH: under ASan,
  # dlopen is called from libasan's interceptor, whose RUNPATH glibc would search instead.)
  add_test(NAME samples.dlopen_host_env
    COMMAND sample_dlopen_host --steps 300 --env builtin:point_reach ${out}/policy.lfdp)
  set_tests_properties(samples.dlopen_host_env PROPERTIES
    ENVIRONMENT "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/lib"
    FIXTURES_REQUIRED samples_policy PASS_REGULAR_EXPRESSION "dlopen_host: OK"
    LABELS "abi;samples" TIMEOUT 120)

  # Refusals: exit status 2 and the reason. A table version the library does not serve:
  add_test(NAME samples.dlopen_host_refuses_abi
    COMMAND ${expect} 2 "refusing: .*does not serve function-table version [0-9]+"
            $<TARGET_FILE:sample_dlopen_host> --library ${lib} --abi-version 99
            ${out}/policy.lfdp)
  # Impostor libraries: a newer and an older major version, a short table, no
  # lfd_get_api, and no file at all. (An older minor of the same major cannot be faked
  # while the header is x.0.0; dlopen_host checks it the same way.)
  math(EXPR next_major "${PROJECT_VERSION_MAJOR} + 1")
  math(EXPR prev_major "${PROJECT_VERSION_MAJOR} - 1")
  math(EXPR v_next "${next_major} * 1000000")
  math(EXPR v_prev "${prev_major} * 1000000 + 999999")
  math(EXPR v_this "${PROJECT_VERSION_MAJOR} * 1000000 + ${PROJECT_VERSION_MINOR} * 1000 + ${PROJECT_VERSION_PATCH}")
  set(fakes "newer_major\;${v_next}\;496\;major version ${next_major}"
            "older_major\;${v_prev}\;496\;major version ${prev_major}"
            "short\;${v_this}\;16\;returned a 16-byte table")
  foreach(fake ${fakes})
    list(GET fake 0 fname)
    list(GET fake 1 fversion)
    list(GET fake 2 fsize)
    list(GET fake 3 fexpect)
    add_library(abi_fake_lfd_${fname} MODULE fake_lfd.c)
    target_include_directories(abi_fake_lfd_${fname} PRIVATE ${CMAKE_SOURCE_DIR}/include)
    target_compile_definitions(abi_fake_lfd_${fname} PRIVATE
      FAKE_VERSION=${fversion}u FAKE_TABLE_SIZE=${fsize}u)
    set_target_properties(abi_fake_lfd_${fname} PROPERTIES C_VISIBILITY_PRESET hidden)
    add_dependencies(sample_dlopen_host abi_fake_lfd_${fname})
    add_test(NAME samples.dlopen_host_refuses_${fname}
      COMMAND ${expect} 2 "refusing: .*${fexpect}"
              $<TARGET_FILE:sample_dlopen_host> --library $<TARGET_FILE:abi_fake_lfd_${fname}>
              ${out}/policy.lfdp)
  endforeach()
  add_library(abi_fake_lfd_nosym MODULE fake_lfd.c)
  target_include_directories(abi_fake_lfd_nosym PRIVATE ${CMAKE_SOURCE_DIR}/include)
  target_compile_definitions(abi_fake_lfd_nosym PRIVATE FAKE_NO_GET_API)
  set_target_properties(abi_fake_lfd_nosym PROPERTIES C_VISIBILITY_PRESET hidden)
  add_dependencies(sample_dlopen_host abi_fake_lfd_nosym)
  add_test(NAME samples.dlopen_host_refuses_nosym
    COMMAND ${expect} 2 "refusing: .*has no lfd_get_api"
            $<TARGET_FILE:sample_dlopen_host> --library $<TARGET_FILE:abi_fake_lfd_nosym>
            ${out}/policy.lfdp)
  add_test(NAME samples.dlopen_host_refuses_missing
    COMMAND ${expect} 2 "refusing: cannot load"
            $<TARGET_FILE:sample_dlopen_host> --library ${out}/no_such_liblfd.so
            ${out}/policy.lfdp)
  set(refusals abi newer_major older_major short nosym missing)
  foreach(r ${refusals})
    set_tests_properties(samples.dlopen_host_refuses_${r} PROPERTIES
      LABELS "abi;samples" TIMEOUT 60 FIXTURES_REQUIRED samples_dir)
  endforeach()
endif()
