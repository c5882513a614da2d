include(GoogleTest)

# avoidlab_test(NAME SOURCES ... LIBS ... [LABEL unit|closed_loop|cli])
# Test code is about half of every build's compile time, and the work it
# checks runs in the libraries, which keep their build type's optimiser: so
# the test sources compile at AVOIDLAB_TEST_OPTIMIZATION (-O1 by default;
# the sanitizer presets set -O0, which halves their compile time).
set(AVOIDLAB_TEST_OPTIMIZATION "-O1" CACHE STRING
    "Optimisation flag of the unit-test sources")
function(avoidlab_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main
                                        avoidlab_warnings)
  target_compile_options(${name} PRIVATE ${AVOIDLAB_TEST_OPTIMIZATION})
  gtest_discover_tests(${name} NO_PRETTY_VALUES PROPERTIES LABELS ${T_LABEL}
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(plant)
add_subdirectory(estimators)
add_subdirectory(guidance)
add_subdirectory(association)
add_subdirectory(config)
add_subdirectory(record)
add_subdirectory(stats)
add_subdirectory(episode)
add_subdirectory(metrics)
add_subdirectory(study)
add_subdirectory(tuning)
add_subdirectory(comparison)
add_subdirectory(database)
add_subdirectory(cli)

if(TARGET avoidlab)
  # Command-line tests: exit codes, messages, no partial output, determinism,
  # `tune` (bad input, kill and Ctrl-C with --resume, threads, overlay), and
  # runs.csv byte-identical to the recorded pre-refactor episode; signals,
  # kill and --resume, the --out policy and a full disk (interruptions);
  # a recorded run replayed bit for bit, and malformed logs (replay); the
  # study database: round trip, listing and diff, import, two writers,
  # Ctrl-C and SIGKILL, bad database files (studies).
  foreach(name config_errors determinism outputs tune golden_runs compare
               interruptions replay studies)
    add_test(NAME cli.${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${name}.sh
                     $<TARGET_FILE:avoidlab>)
    set_tests_properties(cli.${name} PROPERTIES LABELS cli)
  endforeach()
  # Under mpirun (docs/mpi.md): byte-identical to one process, config
  # errors, Ctrl-C; skipped (77, with the reason) in a build without MPI.
  # Label mpi: the sanitizer presets build no command line, so it never runs there.
  if(AVOIDLAB_MPI)
    set(_avoidlab_mpiexec ${MPIEXEC_EXECUTABLE})
  else()
    set(_avoidlab_mpiexec "")
  endif()
  add_test(NAME cli.mpi
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi.sh
                   $<TARGET_FILE:avoidlab> "${_avoidlab_mpiexec}")
  set_tests_properties(cli.mpi PROPERTIES LABELS "cli;mpi"
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
  # The executor itself under mpirun with 2 and 3 ranks (a plain program:
  # rank 0 checks, the others serve).
  if(TARGET avoidlab_mpi)
    add_executable(test_mpi_executor mpi/mpi_executor_test.cc)
    target_link_libraries(test_mpi_executor PRIVATE avoidlab::mpi
                                                    avoidlab_warnings)
    foreach(np 2 3)
      add_test(NAME mpi.executor_np${np}
               COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${np}
                       $<TARGET_FILE:test_mpi_executor>)
      # Open MPI refuses root without these (harmless for other users).
      set_tests_properties(mpi.executor_np${np} PROPERTIES LABELS mpi
        TIMEOUT 120 ENVIRONMENT
        "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    endforeach()
  endif()
  # The plot scripts on synthetic outputs (skips without matplotlib).
  add_test(NAME cli.plots
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plots/plots.sh
                   $<TARGET_FILE:avoidlab>)
  set_tests_properties(cli.plots PROPERTIES LABELS cli)
  # Structured fuzzing of the command line (tests/fuzz/README.md): a fixed
  # sample of generated cases against the exit-status and output oracle
  # (about 1 minute on 2 cores with other tests running).
  add_test(NAME cli.fuzz
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_cli.py
                   $<TARGET_FILE:avoidlab> --cases 400 --seed 1)
  set_tests_properties(cli.fuzz PROPERTIES LABELS cli TIMEOUT 300)
endif()

# The numpy baseline of the EKF-step benchmark
# (benchmarks/python_ekf_baseline.py): its --check and a short Python-only
# timing, a second or so; skipped (exit 77) without numpy. Debian's python3
# has numpy; a pyenv python3 first on PATH may not.
if(EXISTS /usr/bin/python3)
  set(_avoidlab_numpy_python /usr/bin/python3)
else()
  set(_avoidlab_numpy_python python3)
endif()
add_test(NAME cli.python_ekf_baseline
         COMMAND ${_avoidlab_numpy_python}
                 ${PROJECT_SOURCE_DIR}/benchmarks/python_ekf_baseline.py
                 --check --steps 200 --repetitions 1 --no-cpp)
set_tests_properties(cli.python_ekf_baseline PROPERTIES
                     LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 60)

# Every benchmark for one iteration (benchmarks/benchmark_budget.h): the
# suite must run and compute its counters; its speed is never asserted.
if(TARGET avoidlab_benchmarks)
  add_test(NAME benchmarks.smoke COMMAND avoidlab_benchmarks)
  set_tests_properties(benchmarks.smoke PROPERTIES
                       ENVIRONMENT AVOIDLAB_BENCHMARK_SMOKE=1
                       LABELS benchmark TIMEOUT 120)
  add_test(NAME benchmarks.perf_report
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/perf_report.sh
                   $<TARGET_FILE:avoidlab_benchmarks> ${_avoidlab_numpy_python})
  set_tests_properties(benchmarks.perf_report PROPERTIES
                       LABELS benchmark TIMEOUT 120)
endif()

# Every reference to a document resolves (tests/references/check_references.py):
# docs/*.md with its section or §N, citations of the Markdown files at the
# root, and the relative links and anchors of the Markdown; a self-test first.
if(EXISTS /usr/bin/python3)
  set(_avoidlab_docs_python /usr/bin/python3)
else()
  set(_avoidlab_docs_python python3)
endif()
add_test(NAME docs.references
         COMMAND ${_avoidlab_docs_python}
                 ${CMAKE_CURRENT_SOURCE_DIR}/references/check_references.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.references PROPERTIES LABELS cli TIMEOUT 60)

# The installed package from outside (tests/install/install_test.sh):
# install, move the prefix, build examples/custom_estimator against it, run
# its conformance suite and fly its plug-in through the commands.
if(TARGET avoidlab)
  add_test(NAME install.custom_estimator
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   "${_avoidlab_mpiexec}")
  set_tests_properties(install.custom_estimator PROPERTIES
                       LABELS "cli;install" TIMEOUT 900)
endif()
# The Debian packages, the Python one included, in a fresh debootstrap'd
# Debian 12 (tests/install/deb_chroot_test.sh, about 40 s; root only).
if(TARGET avoidlab AND TARGET _avoidlab)
  add_test(NAME install.deb_chroot
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_chroot_test.sh
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(install.deb_chroot PROPERTIES
                       LABELS "cli;install" TIMEOUT 900 SKIP_RETURN_CODE 77
                       RESOURCE_LOCK cpack)
  set_tests_properties(install.custom_estimator PROPERTIES RESOURCE_LOCK cpack)
endif()

# The Python package against the command line (tests/python/test_api.py),
# from the build tree, with Debian's python3.
if(TARGET _avoidlab)
  add_test(NAME python.api
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_api.py
                   $<TARGET_FILE:avoidlab>)
  set_tests_properties(python.api PROPERTIES LABELS "python"
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
                       TIMEOUT 300)
endif()
# The study database from Python and a tuning journal in Optuna's storage,
# drawn by Optuna's matplotlib visualisations.
if(TARGET _avoidlab)
  add_test(NAME python.database
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_database.py
                   $<TARGET_FILE:avoidlab>)
  set_tests_properties(python.database PROPERTIES LABELS "python"
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg"
                       TIMEOUT 300)
endif()
# The HTML report in a real headless browser: Debian's chromium driven by
# playwright-core (tests/browser, installed by scripts/install-deps.sh).
if(TARGET avoidlab)
  find_program(AVOIDLAB_NODE node)
  if(AVOIDLAB_NODE)
    add_test(NAME browser.report
             COMMAND ${AVOIDLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_test.mjs
                     $<TARGET_FILE:avoidlab>)
  else()
    add_test(NAME browser.report
             COMMAND sh -c "echo 'browser.report needs node (scripts/install-deps.sh installs it)'; exit 1")
  endif()
  set_tests_properties(browser.report PROPERTIES LABELS "cli;browser" TIMEOUT 300)
endif()
# The package's type hints (py.typed is a promise): mypy --strict over it
# and the stub of its C++ module (python/mypy.ini).
if(TARGET _avoidlab)
  add_test(NAME python.types
           COMMAND ${Python_EXECUTABLE} -m mypy --config-file
                   ${PROJECT_SOURCE_DIR}/python/mypy.ini --cache-dir
                   ${CMAKE_CURRENT_BINARY_DIR}/mypy_cache -p avoidlab
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  set_tests_properties(python.types PROPERTIES LABELS "python" TIMEOUT 300)
endif()
# The Python examples (examples/python/), each with a short budget.
if(TARGET _avoidlab)
  add_test(NAME python.example_table2
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/table2.py
                   40 ${CMAKE_CURRENT_BINARY_DIR}/table2.png)
  add_test(NAME python.example_numpy_ekf
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/numpy_ekf.py 6)
  add_test(NAME python.example_optuna_vs_nlopt
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/optuna_vs_nlopt.py
                   --evaluations 4 --runs 20 --validation-runs 20 --threads 2
                   --save-optuna ${CMAKE_CURRENT_BINARY_DIR}/optuna_smoke.json)
  set_tests_properties(python.example_table2 python.example_numpy_ekf
                       python.example_optuna_vs_nlopt PROPERTIES
                       LABELS "python"
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
                       TIMEOUT 300)
  set_tests_properties(python.example_numpy_ekf PROPERTIES
                       PASS_REGULAR_EXPRESSION "status differs in 0;")
endif()
