phasespace_add_test(phasespace_app_tests
  SOURCES simulate_cli_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_app_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_app_tests phasespace)

phasespace_add_test(phasespace_animate_cli_tests
  SOURCES animate_cli_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_animate_cli_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_animate_cli_tests phasespace)

find_package(nlohmann_json 3.10 REQUIRED)
phasespace_add_test(phasespace_interactive_tests
  SOURCES interactive_test.cpp density_counts_test.cpp
  LIBRARIES phasespace_app GTest::gmock)

phasespace_add_test(phasespace_interactive_cli_tests
  SOURCES interactive_cli_test.cpp
  LIBRARIES phasespace_core nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(phasespace_interactive_cli_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_interactive_cli_tests phasespace)
phasespace_add_test(phasespace_bad_input_tests
  SOURCES bad_input_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_bad_input_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_bad_input_tests phasespace)

phasespace_add_test(phasespace_render_watch_tests
  SOURCES render_watch_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_render_watch_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_render_watch_tests phasespace)

phasespace_add_test(phasespace_fault_tests
  SOURCES fault_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_fault_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_fault_tests phasespace)

# Peak RSS against the memory budget (not under the sanitizers, whose shadow memory is not the
# program's).
if(NOT PHASESPACE_SANITIZE)
  phasespace_add_test(phasespace_budget_rss_tests
    SOURCES budget_test.cpp
    LIBRARIES phasespace_scene GTest::gmock)
  target_compile_definitions(phasespace_budget_rss_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
  add_dependencies(phasespace_budget_rss_tests phasespace)
endif()
phasespace_add_test(phasespace_harden_tests
  SOURCES harden_test.cpp classes_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_harden_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_harden_tests phasespace)

# An out-of-memory names what was asked (core::name_request) in one line, with the environment's
# exit code: here std::bad_alloc, as the 16 million initial states and springs of this run (256 +
# 640 MB) need more than the 400 MB the address space is capped at (the runs themselves are
# streamed). Not under the sanitizers, which reserve terabytes.
if(NOT PHASESPACE_SANITIZE)
  add_test(NAME phasespace_out_of_memory_is_one_line_and_exit_5
           COMMAND sh -c "ulimit -v 400000 && \"$1\" simulate --ensemble grid:4000:4000:-1:1:-1:1 --steps 0 --budget output=64G -o /dev/null 2>&1; echo \"exit $?\""
                   sh $<TARGET_FILE:phasespace>)
  set_tests_properties(phasespace_out_of_memory_is_one_line_and_exit_5 PROPERTIES
                       PASS_REGULAR_EXPRESSION "^phasespace: error: out of memory for an ensemble of 16000000 springs \\(about 610 MiB\\) from --ensemble grid:4000:4000:-1:1:-1:1\nexit 5\n$")
endif()

find_package(Boost 1.74 REQUIRED)
phasespace_add_test(phasespace_schemes_cli_tests
  SOURCES schemes_cli_test.cpp
  LIBRARIES phasespace_core nlohmann_json::nlohmann_json Boost::headers GTest::gmock)
target_compile_definitions(phasespace_schemes_cli_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_schemes_cli_tests phasespace)

# Vector figures (render -o fig.pdf|fig.svg): one ctest test per case of vector_cli_test.py,
# and one SSIM case per lecture figure (light and dark theme).
set(vector_cases text fonts page_size svg handout deterministic errors interactive raster
    pixel_fact font_not_embeddable)
foreach(case ${vector_cases})
  add_test(NAME VectorFigures.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vector_cli_test.py
                   --phasespace $<TARGET_FILE:phasespace> --source ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(VectorFigures.${case} PROPERTIES TIMEOUT 300)
endforeach()
set(lecture_scenes convergence damped eigenvalues energy ensemble euler-spirals-animation
    explicit-implicit five-schemes phase-area-animation phase-area phase-plane positions
    rk4-heun-animation stability-sweep stability symplectic-ellipse symplectic-limit)
# The SSIM cases check geometry, not memory: the sanitizer build (three to five times slower
# per render) runs two of them, the Release build all seventeen.
if(PHASESPACE_SANITIZE)
  set(lecture_scenes five-schemes convergence)
endif()
foreach(name ${lecture_scenes})
  add_test(NAME VectorFigures.ssim.${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vector_cli_test.py
                   --phasespace $<TARGET_FILE:phasespace> --source ${PROJECT_SOURCE_DIR}
                   ssim ${name}.toml)
  set_tests_properties(VectorFigures.ssim.${name} PROPERTIES TIMEOUT 300)
endforeach()
# simulate --format csv|npy|hdf5, --springs shards and merge; NPY and HDF5 read back with
# Debian's numpy and h5py (read_samples.py), shards through GNU parallel
phasespace_add_test(phasespace_sample_files_tests
  SOURCES sample_files_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_sample_files_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_sample_files_tests phasespace)

# Start-up: phasespace itself loads neither HDF5 (loaded when an HDF5 file is first written or
# read: io/hdf5_library.h) nor the HTTP server and its TLS (linked into phasespace-serve only:
# app/server_binary.h); both cost a figure's process about 25 ms of CPU when they were linked.
add_test(NAME Startup.PhasespaceLoadsNeitherHdf5NorTheHttpServer
         COMMAND ldd $<TARGET_FILE:phasespace>)
set_tests_properties(Startup.PhasespaceLoadsNeitherHdf5NorTheHttpServer PROPERTIES
  PASS_REGULAR_EXPRESSION "libcairo"
  FAIL_REGULAR_EXPRESSION "hdf5|libcurl|libssl|libcrypto|httplib|gnutls|krb5")
# ... and hands serve over to phasespace-serve; without it, one line naming where it looked
# and exit code 5
add_test(NAME Startup.ServeWithoutPhasespaceServeSaysWhereItLookedAndExitsFive
         COMMAND sh -c "d=$(mktemp -d) && cp \"$1\" \"$d/phasespace\" && \"$d/phasespace\" serve --port 0 2>&1; echo \"exit $?\"; rm -rf \"$d\""
                 sh $<TARGET_FILE:phasespace>)
set_tests_properties(Startup.ServeWithoutPhasespaceServeSaysWhereItLookedAndExitsFive PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace: error: serve runs in phasespace-serve, which cannot be started from [^\n]*/phasespace-serve or [^\n]*/libexec/phasespace/phasespace-serve: No such file or directory\nexit 5\n$")
