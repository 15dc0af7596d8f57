find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(mpctune_core_tests
  unit/ackermann_test.cpp
  unit/mpc_test.cpp
  unit/margins_test.cpp
  unit/octave_reference_test.cpp
  unit/paper_test.cpp
  unit/plant_test.cpp
  unit/poles_test.cpp)
target_include_directories(mpctune_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpctune_core_tests PRIVATE mpctune::core GTest::gtest_main)
gtest_discover_tests(mpctune_core_tests DISCOVERY_TIMEOUT 60)

# The closed-loop simulation with the controllers of mpctune::study (the MPC is the C runtime).
add_executable(mpctune_simulation_tests unit/simulation_test.cpp)
target_include_directories(mpctune_simulation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpctune_simulation_tests PRIVATE mpctune::study GTest::gtest_main)
gtest_discover_tests(mpctune_simulation_tests DISCOVERY_TIMEOUT 60)

add_executable(mpctune_tuner_tests unit/tuner_test.cpp unit/placement_test.cpp)
target_include_directories(mpctune_tuner_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/tuner/src)
target_link_libraries(mpctune_tuner_tests PRIVATE mpctune::tuner GTest::gtest_main)
gtest_discover_tests(mpctune_tuner_tests DISCOVERY_TIMEOUT 60)

# The layers as a program uses them: errors as data, placed by field; the study on a typed config.
add_executable(mpctune_study_tests unit/study_test.cpp unit/spec_grid_test.cpp unit/robustness_test.cpp unit/parallel_test.cpp)
target_link_libraries(mpctune_study_tests PRIVATE mpctune::study GTest::gtest_main)
gtest_discover_tests(mpctune_study_tests DISCOVERY_TIMEOUT 60)

# The design auto takes against an independent search of the gentlest realizable design
# (tests/reference/gentlest_search.hpp, with its own self-checks in the same file).
add_executable(mpctune_gentlest_tests unit/gentlest_test.cpp)
target_include_directories(mpctune_gentlest_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpctune_gentlest_tests PRIVATE mpctune::study GTest::gtest_main)
gtest_discover_tests(mpctune_gentlest_tests DISCOVERY_TIMEOUT 60)

# The readers of mpctune a2l (the A2L grammar, the ELF symbol table) on images and files built
# to break them.
add_executable(mpctune_ecu_files_tests unit/ecu_files_test.cpp)
target_link_libraries(mpctune_ecu_files_tests PRIVATE mpctune_ecu_files GTest::gtest_main)
gtest_discover_tests(mpctune_ecu_files_tests DISCOVERY_TIMEOUT 60)

# The module loader and the modules' ABI versions, with a module of the wrong version (built as C
# from the two ABI headers).
add_library(mpctune_wrong_abi_module MODULE unit/wrong_abi_module.c)
target_include_directories(mpctune_wrong_abi_module PRIVATE ${PROJECT_SOURCE_DIR}/tuner/src ${PROJECT_SOURCE_DIR}/plot)
set_target_properties(mpctune_wrong_abi_module PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/wrong_abi
  C_VISIBILITY_PRESET hidden)
add_executable(mpctune_module_tests unit/module_test.cpp)
target_include_directories(mpctune_module_tests PRIVATE ${PROJECT_SOURCE_DIR}/tuner/src ${PROJECT_SOURCE_DIR}/plot)
target_link_libraries(mpctune_module_tests PRIVATE mpctune_module_loader GTest::gtest_main)
target_compile_definitions(mpctune_module_tests PRIVATE
  MPCTUNE_IPOPT_MODULE_NAME="$<TARGET_FILE_NAME:mpctune_ipopt>"
  MPCTUNE_PLOT_MODULE_NAME="$<TARGET_FILE_NAME:mpctune_plot>"
  MPCTUNE_WRONG_ABI_DIR="$<TARGET_FILE_DIR:mpctune_wrong_abi_module>"
  MPCTUNE_WRONG_ABI_NAME="$<TARGET_FILE_NAME:mpctune_wrong_abi_module>")
add_dependencies(mpctune_module_tests mpctune_ipopt mpctune_plot mpctune_wrong_abi_module)
gtest_discover_tests(mpctune_module_tests DISCOVERY_TIMEOUT 60)

find_package(nlohmann_json 3 CONFIG REQUIRED)
add_executable(mpctune_cli_tests cli/cli_test.cpp)
target_link_libraries(mpctune_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(mpctune_cli_tests PRIVATE
  MPCTUNE_EXE="$<TARGET_FILE:mpctune_cli>"
  MPCTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(mpctune_cli_tests mpctune_cli)
gtest_discover_tests(mpctune_cli_tests DISCOVERY_TIMEOUT 60)

# How outputs are written (cli/output.hpp): devices, FIFOs, links, a full file system, run as
# the program. The full file system needs root to mount a tmpfs, and is skipped without.
add_executable(mpctune_write_tests cli/write_test.cpp)
target_link_libraries(mpctune_write_tests PRIVATE GTest::gtest_main)
target_compile_definitions(mpctune_write_tests PRIVATE
  MPCTUNE_EXE="$<TARGET_FILE:mpctune_cli>"
  MPCTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(mpctune_write_tests mpctune_cli)
gtest_discover_tests(mpctune_write_tests DISCOVERY_TIMEOUT 60)

# The Python module against the program (Debian's python3, with numpy), and its example script
# (matplotlib, to a PNG).
if(TARGET mpctune_python)
  add_test(NAME python.module COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/test_mpctune.py)
  add_test(NAME python.example
           COMMAND bash -c "out=$(mktemp --suffix=.png) && trap 'rm -f \"$out\"' EXIT && \
                   /usr/bin/python3 ${PROJECT_SOURCE_DIR}/examples/python/tune_paper.py \"$out\" && \
                   head -c 8 \"$out\" | od -An -c | grep -q 'P   N   G'")
  set_tests_properties(python.module python.example PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPCTUNE=$<TARGET_FILE:mpctune_cli>")
endif()

# tune --report: a self-contained HTML page, rendered in headless Chromium (skipped, with the
# reason, where Chromium cannot start).
add_test(NAME cli.html_report
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/html_report.py $<TARGET_FILE:mpctune_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.html_report PROPERTIES SKIP_RETURN_CODE 77)

# The Debian package (make package) unpacked and run.
add_test(NAME package.deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.deb PROPERTIES RUN_SERIAL TRUE)

# The bash completion and the man page, generated at build time from the program's help.
add_test(NAME cli.man_and_completion
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/man_and_completion.sh ${PROJECT_BINARY_DIR}/cli ${PROJECT_SOURCE_DIR})

# The generated headers as C89/C99/C11/C++17 under strict warnings, with gcc and clang.
file(GLOB golden_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.h)
foreach(header IN LISTS golden_headers)
  get_filename_component(name ${header} NAME_WE)
  add_test(NAME codegen.compile_matrix.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/compile_matrix.sh ${header})
endforeach()
# The reference runtime's own source, float and double, the same matrix.
add_test(NAME codegen.compile_matrix.runtime
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/compile_matrix.sh --runtime)
# header.storage: calibration: each header with its FILE.c.
file(GLOB calibration_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/calibration/*.h)
foreach(header IN LISTS calibration_headers)
  get_filename_component(name ${header} NAME_WE)
  add_test(NAME codegen.compile_matrix.calibration.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/compile_matrix.sh ${header})
endforeach()

# Our own rules for the emitted text (docs/header.md): literals, comments, names, sizes.
add_executable(mpctune_header_text_tests codegen/header_text_test.cpp)
target_link_libraries(mpctune_header_text_tests PRIVATE GTest::gtest_main)
target_compile_definitions(mpctune_header_text_tests PRIVATE MPCTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(mpctune_header_text_tests DISCOVERY_TIMEOUT 60)

# cppcheck's MISRA C:2012 addon on the runtime and every golden header (docs/header.md), and
# proof that the check fails: a golden header with an integer gain must be refused.
add_test(NAME codegen.misra COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/misra_check.sh ${golden_headers}
                                    ${calibration_headers})
add_test(NAME codegen.misra_refuses_a_violation
         COMMAND bash -c "dir=$(mktemp -d) && sed 's/^#define HDCT_SYNC_KY .*/#define HDCT_SYNC_KY 010/' \
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/hdct_1to3_upshift.h > $dir/int_gain.h && \
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/misra_check.sh $dir/int_gain.h; rm -rf $dir")
set_tests_properties(codegen.misra_refuses_a_violation PROPERTIES
                     PASS_REGULAR_EXPRESSION "misra-c2012-[0-9.]+.*FAIL int_gain[.]h")

# P_PARAMS fills every array it initializes (MISRA C:2012 rule 9.3): a golden header whose
# P_PARAMS lacks one zero must be refused.
add_test(NAME codegen.misra_refuses_a_partial_array
         COMMAND bash -c "dir=$(mktemp -d) && sed 's/0.0545527898f, 0.0f, /0.0545527898f, /' \
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/hdct_1to3_upshift.h > $dir/short.h && \
                 ! cmp -s ${CMAKE_CURRENT_SOURCE_DIR}/golden/hdct_1to3_upshift.h $dir/short.h && \
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/misra_check.sh $dir/short.h; rm -rf $dir")
set_tests_properties(codegen.misra_refuses_a_partial_array PROPERTIES
                     PASS_REGULAR_EXPRESSION "misra-c2012-9[.]3.*FAIL short[.]h")

# A header and a runtime of different scalar types do not compile together.
add_test(NAME codegen.scalar_mismatch_refused
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/scalar_mismatch.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/hdct_1to3_upshift.h ${CMAKE_CURRENT_SOURCE_DIR}/golden/paper_fig5.h)

# The runtime has no fused multiply-add where gcc (gnu11, an x86 with FMA) and clang would
# contract, and would have without its pragmas.
add_test(NAME codegen.no_fused_multiply_add COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/no_fma.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(codegen.no_fused_multiply_add PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL")

# Software in the loop: the C runtime with a golden header's P_PARAMS against an independent
# reference of the law, and against the study's own closed loop, float and double; and with the
# same example's calibration struct (header.storage: calibration), the .c built in.
set(sil_calibration_float hdct_1to3_upshift)
set(sil_calibration_double paper_fig5)
foreach(scalar float double)
  add_executable(mpctune_sil_${scalar} codegen/sil_test.cpp golden/calibration/${sil_calibration_${scalar}}.c)
  target_include_directories(mpctune_sil_${scalar} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(mpctune_sil_${scalar} PRIVATE mpctune::runtime mpctune::study GTest::gtest_main)
  target_compile_definitions(mpctune_sil_${scalar} PRIVATE MPCTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(scalar STREQUAL "double")
    target_compile_definitions(mpctune_sil_${scalar} PRIVATE MPCTUNE_RT_DOUBLE)
  endif()
  gtest_discover_tests(mpctune_sil_${scalar} TEST_PREFIX "${scalar}." DISCOVERY_TIMEOUT 60)
endforeach()

# tune --a2l, mpctune a2l --elf and the strict A2L grammar check (which must fail on each kind
# of error).
add_test(NAME codegen.a2l
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/a2l.sh $<TARGET_FILE:mpctune_cli> ${PROJECT_SOURCE_DIR})

# examples/ecu as a stand-alone CMake project against the installed package.
add_test(NAME codegen.cmake_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/codegen/consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# docs/bad_input.md is generated from tests/bad_configs: a fresh run must give the same page.
add_test(NAME docs.bad_input_table
         COMMAND bash -c "diff -u ${PROJECT_SOURCE_DIR}/docs/bad_input.md <(bash ${PROJECT_SOURCE_DIR}/docs/bad_input.sh $<TARGET_FILE:mpctune_cli>)")

# The same bytes on every BLAS and both backends: every example and tests/determinism/*.yaml
# under reference BLAS and OpenBLAS (two kernels, one and two threads), compared byte for byte.
add_test(NAME determinism.blas_matrix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/determinism/blas_matrix.sh $<TARGET_FILE:mpctune_cli> ${PROJECT_SOURCE_DIR})
# docs/validation.md (with its figures) and docs/user_guide.md are generated by their scripts
# from real runs: a fresh run must give the same pages and figures.
add_test(NAME docs.validation_page
         COMMAND bash -c "dir=$(mktemp -d) && trap 'rm -rf \"$dir\"' EXIT && \
                 bash ${PROJECT_SOURCE_DIR}/docs/validation.sh $<TARGET_FILE:mpctune_cli> \"$dir\" && \
                 diff -u ${PROJECT_SOURCE_DIR}/docs/validation.md \"$dir/validation.md\" && \
                 for f in ${PROJECT_SOURCE_DIR}/docs/figures/*.png; do cmp \"$f\" \"$dir/figures/$(basename \"$f\")\" || exit 1; done")
# (Its Python section needs the module, which a sanitizer build does not make.)
if(TARGET mpctune_python)
  add_test(NAME docs.user_guide_page
           COMMAND bash -c "file=$(mktemp) && trap 'rm -f \"$file\"' EXIT && \
                   bash ${PROJECT_SOURCE_DIR}/docs/user_guide.sh $<TARGET_FILE:mpctune_cli> \"$file\" && \
                   diff -u ${PROJECT_SOURCE_DIR}/docs/user_guide.md \"$file\"")
endif()
# docs/calibration.md is what its script prints from real runs (tune, cc, a2l, the ECU).
add_test(NAME docs.calibration_page
         COMMAND bash -c "file=$(mktemp) && trap 'rm -f \"$file\"' EXIT && \
                 bash ${PROJECT_SOURCE_DIR}/docs/calibration.sh $<TARGET_FILE:mpctune_cli> \"$file\" && \
                 diff -u ${PROJECT_SOURCE_DIR}/docs/calibration.md \"$file\"")
# docs/robustness.md is what its script prints from real runs of examples/robustness_study.yaml.
add_test(NAME docs.robustness_page
         COMMAND bash -c "file=$(mktemp) && trap 'rm -f \"$file\"' EXIT && \
                 bash ${PROJECT_SOURCE_DIR}/docs/robustness.sh $<TARGET_FILE:mpctune_cli> \"$file\" && \
                 diff -u ${PROJECT_SOURCE_DIR}/docs/robustness.md \"$file\"")
# docs/studies.md and its figure are what its script writes from real runs of the schedule,
# sweep and robustness examples: a fresh run must give the same page and the same PNG bytes.
add_test(NAME docs.studies_page
         COMMAND bash -c "dir=$(mktemp -d) && trap 'rm -rf \"$dir\"' EXIT && \
                 bash ${PROJECT_SOURCE_DIR}/docs/studies.sh $<TARGET_FILE:mpctune_cli> \"$dir\" && \
                 diff -u ${PROJECT_SOURCE_DIR}/docs/studies.md \"$dir/studies.md\" && \
                 for f in ${PROJECT_SOURCE_DIR}/docs/figures/studies/*.png; do cmp \"$f\" \"$dir/figures/studies/$(basename \"$f\")\" || exit 1; done")
# tests/reference/theory_checks.txt is the output of the script beside it (plain Python 3).
add_test(NAME docs.theory_checks_output
         COMMAND bash -c "diff -u ${PROJECT_SOURCE_DIR}/tests/reference/theory_checks.txt <(python3 ${PROJECT_SOURCE_DIR}/tests/reference/theory_checks.py)")
# The repository stands alone: no file refers to one outside it (the design is docs/design.md),
# and every page and example that README.md and docs/*.md name exists.
add_test(NAME docs.repository_stands_alone
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/stands_alone.sh ${PROJECT_SOURCE_DIR})

# The sources against .clang-format, and clang-tidy on the product's sources with the build's
# compile commands (tests/lint/); each with proof that it can fail. In the ci preset only: the
# other builds compile the same sources.
if(MPCTUNE_LINT)
  add_test(NAME lint.format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/format.sh ${PROJECT_SOURCE_DIR})
  add_test(NAME lint.format_refuses COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/format.sh ${PROJECT_SOURCE_DIR} --refuses)
  add_test(NAME lint.tidy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/tidy.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  add_test(NAME lint.tidy_refuses
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/tidy.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} --refuses)
  set_tests_properties(lint.format lint.tidy PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL")
  # clang-tidy runs on every core itself, and is the longest test: started first, alone.
  set_tests_properties(lint.tidy PROPERTIES COST 1000 PROCESSORS 2)
endif()
# The longest tests start first when ctest runs several at once (ctest's own timings take over
# after the first run of a build folder).
set_tests_properties(determinism.blas_matrix codegen.misra PROPERTIES COST 500)
