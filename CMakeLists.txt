cmake_minimum_required(VERSION 3.25)
project(mocap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MOCAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOCAP_NATIVE "Use AVX2 and FMA (x86-64-v3) when the build machine has them" ON)
# libFuzzer targets (tests/fuzz/, preset `fuzz`, clang only): the reader libraries instrumented for libFuzzer,
# ASan and UBSan, and one fuzz_<target> binary per reader; nothing else is configured.
option(MOCAP_FUZZ "Build only the readers' libFuzzer targets (clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
# __FILE__ relative to the source tree: internal errors name "core/x.cc:12", and the tree's absolute path stays
# out of every object but core/data_dir.cc.
add_compile_options(-fmacro-prefix-map=${CMAKE_SOURCE_DIR}/=)
# GCC 12 reports -Wrestrict false positives inside std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(MOCAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOCAP_FUZZ needs clang (libFuzzer): configure with the preset `fuzz`")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MOCAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# ThreadSanitizer: the parallel loops run on std::threads (core/parallel.h says why).
option(MOCAP_TSAN "Build with ThreadSanitizer" OFF)
if(MOCAP_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  add_compile_definitions(MOCAP_TSAN)
endif()
# x86-64-v3 rather than -march=native: AVX-512 code paths in Eigen trip GCC 12's -Wmaybe-uninitialized, and v3 is
# what the similarity kernels are written for (4 doubles per vector, FMA).
if(MOCAP_NATIVE AND NOT MOCAP_SANITIZE AND NOT MOCAP_TSAN AND NOT MOCAP_FUZZ AND EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo cpuinfo)
  if(cpuinfo MATCHES " avx2 " AND cpuinfo MATCHES " fma " AND cpuinfo MATCHES " bmi2 ")
    add_compile_options(-march=x86-64-v3)
  endif()
endif()
# Debian's Ceres is built for baseline x86-64, where Eigen aligns to 16 bytes. With AVX Eigen would align to 32 and
# allocate dynamic matrices differently, so objects passed to or freed by Ceres would not match: pin 16 everywhere.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=16)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(tinyxml2 REQUIRED)
if(NOT MOCAP_FUZZ)
  find_package(CLI11 REQUIRED)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  # Figures (apps/plot.h): PLplot's C API; its memcairo device comes from Debian's plplot-driver-cairo, loaded
  # at run time from PLplot's own driver folder.
  pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
endif()

# Unity build: the files of each target are compiled in batches of 8, so that the heavy third-party headers
# (Eigen, Ceres, CLI11, nlohmann::json, GoogleTest) are parsed, and their templates instantiated and compiled,
# once per batch instead of once per file: a clean build takes about a third of the time. Names in anonymous
# namespaces therefore have to be unique within a folder (a clash is a compile error, not a silent merge).
# MOCAP_UNITY=OFF compiles file by file, as a check that every file includes what it uses.
option(MOCAP_UNITY "Compile the files of each target in batches (unity build)" ON)
if(MOCAP_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

# One library per folder; sources are every .cc in the folder (and core/io).
function(mocap_library name)
  cmake_parse_arguments(ARG "" "" "DIRS;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(sources "")
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cc)
    list(APPEND sources ${dir_sources})
  endforeach()
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC_DEPS})
  endif()
endfunction()

mocap_library(mocap_core DIRS core core/io PUBLIC_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json
              PRIVATE_DEPS tinyxml2::tinyxml2 TBB::tbb)
target_compile_definitions(mocap_core PUBLIC MOCAP_VERSION="${PROJECT_VERSION}")
# The source tree's absolute path goes into one object only: the last place core/data_dir.cc looks for data/.
set_source_files_properties(${CMAKE_SOURCE_DIR}/core/data_dir.cc PROPERTIES
                            COMPILE_DEFINITIONS MOCAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mocap_library(mocap_calib DIRS calib PUBLIC_DEPS mocap_core Ceres::ceres PRIVATE_DEPS ${OpenCV_LIBS}
              PkgConfig::TOMLPP nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
mocap_library(mocap_reconstruct DIRS reconstruct PUBLIC_DEPS mocap_core Ceres::ceres PRIVATE_DEPS ${OpenCV_LIBS})
mocap_library(mocap_ik DIRS ik PUBLIC_DEPS mocap_core Ceres::ceres)
mocap_library(mocap_similarity DIRS similarity PUBLIC_DEPS mocap_core)
mocap_library(mocap_sim DIRS sim PUBLIC_DEPS mocap_core PRIVATE_DEPS nlohmann_json::nlohmann_json)

# The readers' "bytes -> reader call" table, shared by the fuzz targets and the regression replay in apps_tests.
add_library(mocap_fuzz_entries STATIC ${CMAKE_SOURCE_DIR}/tests/fuzz/reader_entry.cc)
target_link_libraries(mocap_fuzz_entries PUBLIC mocap_core mocap_calib mocap_reconstruct mocap_sim mocap_similarity)
if(MOCAP_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

# The browser viewer (viewer/): three.js and src/ bundled by esbuild from viewer/node_modules (`./run.sh deps`
# installs them from the lock file) into viewer/dist/viewer.js, and embedded with index.html into the binary
# (viewer_bundle.cc), which serves it (`mocap view`) or writes it into a page (`mocap view --export`).
find_program(MOCAP_NODE node REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/viewer/src/*.js)
set(viewer_bundle_cc ${CMAKE_BINARY_DIR}/generated/viewer_bundle.cc)
add_custom_command(OUTPUT ${CMAKE_SOURCE_DIR}/viewer/dist/viewer.js ${viewer_bundle_cc}
                   COMMAND ${MOCAP_NODE} ${CMAKE_SOURCE_DIR}/viewer/build.mjs ${CMAKE_SOURCE_DIR}/viewer/dist/viewer.js
                           ${viewer_bundle_cc}
                   DEPENDS ${viewer_sources} ${CMAKE_SOURCE_DIR}/viewer/index.html ${CMAKE_SOURCE_DIR}/viewer/build.mjs
                           ${CMAKE_SOURCE_DIR}/viewer/package-lock.json
                   WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/viewer
                   COMMENT "Bundling the viewer (esbuild)" VERBATIM)
add_custom_target(viewer_bundle DEPENDS ${viewer_bundle_cc})

# The commands and benchmarks are a library that the binary (apps/main.cc) and the command tests link.
file(GLOB apps_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.cc ${CMAKE_SOURCE_DIR}/bench/*.cc)
list(REMOVE_ITEM apps_sources ${CMAKE_SOURCE_DIR}/apps/main.cc)
add_library(mocap_apps STATIC ${apps_sources})
target_sources(mocap_apps PRIVATE ${viewer_bundle_cc})
# httplib.h (with OpenSSL) stays out of the batches; the generated bundle is one large array of its own.
set_source_files_properties(${CMAKE_SOURCE_DIR}/apps/view_command.cc ${viewer_bundle_cc} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_dependencies(mocap_apps viewer_bundle)
target_include_directories(mocap_apps PUBLIC ${CMAKE_SOURCE_DIR})
# Our libraries come before Ceres on the link line. Debian's libceres.a is built for baseline x86-64, where
# Eigen allocates with plain malloc; with AVX ours over-allocate and keep the original pointer in front of
# the data. Both define the same Eigen templates weakly and the first definition the linker meets wins: had
# a Ceres member come first, matrices allocated by its copy and freed by ours would break the heap (they
# did: `mocap bench similarity` crashed in free once the commands used row-major matrices that Ceres uses).
target_link_libraries(mocap_apps PUBLIC mocap_similarity mocap_sim mocap_core mocap_calib mocap_reconstruct mocap_ik
                      CLI11::CLI11 nlohmann_json::nlohmann_json ${OpenCV_LIBS} PkgConfig::PLPLOT
                      PkgConfig::HTTPLIB)
# MPI (OpenMPI from Debian) for `mpirun -np N mocap allpairs`; without it the command runs in one process.
# The C API through the C++ component (the project enables C++ only); OpenMPI's C++ bindings are not used.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(mocap_apps PUBLIC MPI::MPI_CXX)
  target_compile_definitions(mocap_apps PRIVATE MOCAP_HAVE_MPI)
endif()
add_executable(mocap ${CMAKE_SOURCE_DIR}/apps/main.cc)
target_link_libraries(mocap PRIVATE mocap_apps)

# `cmake --install build --prefix P`: P/bin/mocap and data/ as P/share/mocap, where the binary looks for it
# (bin/../share/mocap, core/data_dir.h): keep the two folders as they are.
install(TARGETS mocap RUNTIME DESTINATION bin)
install(DIRECTORY data/ DESTINATION share/mocap)

enable_testing()
include(GoogleTest)
# One test executable per folder: tests/<folder>/**/*_test.cc -> <folder>_tests, ctest names prefixed "<folder>.".
# Tests under tests/<folder>/integration/ go to <folder>_integration_tests, labelled integration (seconds each).
function(mocap_tests folder)
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${folder}/*_test.cc)
  file(GLOB_RECURSE integration_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${folder}/integration/*_test.cc)
  if(integration_sources)
    list(REMOVE_ITEM test_sources ${integration_sources})
  endif()
  file(GLOB testing_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/testing/*.cc)
  foreach(kind IN ITEMS unit integration)
    if(kind STREQUAL "unit")
      set(target ${folder}_tests)
      set(sources ${test_sources})
      set(prefix "${folder}.")
      set(properties ENVIRONMENT "MOCAP_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
    else()
      set(target ${folder}_integration_tests)
      set(sources ${integration_sources})
      set(prefix "${folder}.integration.")
      set(properties ENVIRONMENT "MOCAP_SOURCE_DIR=${CMAKE_SOURCE_DIR}" LABELS integration)
    endif()
    if(NOT sources)
      continue()
    endif()
    add_executable(${target} ${sources} ${testing_sources})
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main
                          nlohmann_json::nlohmann_json)
    target_compile_definitions(${target} PRIVATE MOCAP_BINARY_DIR="${CMAKE_BINARY_DIR}"
                               MOCAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    gtest_discover_tests(${target} TEST_PREFIX "${prefix}" DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  endforeach()
endfunction()

mocap_tests(core mocap_core Ceres::ceres ${OpenCV_LIBS})
mocap_tests(calib mocap_calib mocap_sim ${OpenCV_LIBS})
mocap_tests(reconstruct mocap_reconstruct mocap_sim mocap_calib)
mocap_tests(ik mocap_ik mocap_sim)
mocap_tests(similarity mocap_similarity mocap_sim)
mocap_tests(sim mocap_sim)
mocap_tests(apps mocap_core ${OpenCV_LIBS})
# The command tests (tests/apps) run the built binary, and call the exception-to-exit-code mapping and the
# figure drawing directly.
if(TARGET apps_tests)
  add_dependencies(apps_tests mocap)
  target_link_libraries(apps_tests PRIVATE mocap_apps mocap_fuzz_entries)
endif()
if(TARGET apps_integration_tests)
  add_dependencies(apps_integration_tests mocap)
endif()
# The bad-input catalogue (tests/bad_input) runs the built binary on broken inputs.
mocap_tests(bad_input mocap_core)
add_dependencies(bad_input_tests mocap)

# The layering rule of the guide, checked with the tests.
add_test(NAME layering.StagesMeetOnlyInCore COMMAND ${CMAKE_SOURCE_DIR}/tools/check_layering.sh ${CMAKE_SOURCE_DIR})
add_test(NAME layering.CheckFailsOnViolations COMMAND ${CMAKE_SOURCE_DIR}/tools/check_layering_test.sh)

# The command line's contract: help lists the commands, usage errors exit 2, bad files exit 1.
set(expect_exit ${CMAKE_SOURCE_DIR}/tools/expect_exit.sh)
add_test(NAME cli.HelpListsCommands COMMAND ${expect_exit} 0 "info" $<TARGET_FILE:mocap> --help)
add_test(NAME cli.VersionPrintsVersion COMMAND ${expect_exit} 0 "mocap ${PROJECT_VERSION}" $<TARGET_FILE:mocap> --version)
add_test(NAME cli.WrongOptionExitsTwo COMMAND ${expect_exit} 2 "bogus" $<TARGET_FILE:mocap> info --bogus x)
add_test(NAME cli.UnknownCommandExitsTwo COMMAND ${expect_exit} 2 "frobnicate" $<TARGET_FILE:mocap> frobnicate)
add_test(NAME cli.SimulateReportsItsErrorWhenOutIsUnwritable COMMAND ${expect_exit} 2 "unknown scenario 'no-such'"
         $<TARGET_FILE:mocap> simulate --scenario no-such --out ${CMAKE_SOURCE_DIR}/CMakeLists.txt/out)
add_test(NAME cli.MissingFileExitsOne COMMAND ${expect_exit} 1 "no_such_file.json" $<TARGET_FILE:mocap> info no_such_file.json)
add_test(NAME cli.CompareMissingFileExitsOne COMMAND ${expect_exit} 1 "no_such_take.bvh" $<TARGET_FILE:mocap> compare no_such_take.bvh no_such_take.bvh --out compare_out)
add_test(NAME cli.BenchQuickPrintsJson COMMAND ${expect_exit} 0 "\"rate_per_s\"" $<TARGET_FILE:mocap> bench similarity --json --quick)
add_test(NAME cli.BenchCalibQuickComparesTheSolvers COMMAND ${expect_exit} 0 "same rig: yes" $<TARGET_FILE:mocap> bench calib --json --quick)
add_test(NAME cli.BenchReconstructQuickRuns COMMAND ${expect_exit} 0 "tracked_share" $<TARGET_FILE:mocap> bench reconstruct --json --quick)
add_test(NAME cli.DemoRunsTheChain COMMAND ${expect_exit} 0 "pipeline: [0-9]+ stages, 0 failed" $<TARGET_FILE:mocap> demo
         --out ${CMAKE_BINARY_DIR}/test-scratch/demo)
set_tests_properties(cli.DemoRunsTheChain PROPERTIES LABELS integration)
# Installed into a temporary prefix and run from another folder, the binary finds data/ in PREFIX/share/mocap.
add_test(NAME cli.InstalledBinaryRunsWithoutTheSourceTree COMMAND ${CMAKE_SOURCE_DIR}/tools/install_test.sh
         ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/test-scratch/install)
set_tests_properties(cli.InstalledBinaryRunsWithoutTheSourceTree PROPERTIES LABELS integration)
add_test(NAME cli.InfoReadsEverySimulatedOutput COMMAND ${CMAKE_SOURCE_DIR}/tools/info_reads_every_output_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/info-every-output)
set_tests_properties(cli.InfoReadsEverySimulatedOutput PROPERTIES LABELS integration)
add_test(NAME cli.CalibrateRunsOnASimulatedCapture COMMAND ${CMAKE_SOURCE_DIR}/tools/calibrate_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/calibrate)
set_tests_properties(cli.CalibrateRunsOnASimulatedCapture PROPERTIES LABELS integration)
add_test(NAME cli.CalibrateNamesBrokenWandWaves COMMAND ${CMAKE_SOURCE_DIR}/tools/calibrate_robustness_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/calibrate-robustness)
set_tests_properties(cli.CalibrateNamesBrokenWandWaves PROPERTIES LABELS integration)
add_test(NAME cli.DetectFindsSimulatedBlobs COMMAND ${CMAKE_SOURCE_DIR}/tools/detect_test.sh $<TARGET_FILE:mocap>
         ${CMAKE_BINARY_DIR}/test-scratch/detect)
set_tests_properties(cli.DetectFindsSimulatedBlobs PROPERTIES LABELS integration)
add_test(NAME cli.ReconstructWritesTrajectoriesAndNamesBadTakes COMMAND ${CMAKE_SOURCE_DIR}/tools/reconstruct_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/reconstruct)
set_tests_properties(cli.ReconstructWritesTrajectoriesAndNamesBadTakes PROPERTIES LABELS integration)
add_test(NAME cli.PipelineRunsASessionAndNamesFailedStages COMMAND ${CMAKE_SOURCE_DIR}/tools/pipeline_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/pipeline)
set_tests_properties(cli.PipelineRunsASessionAndNamesFailedStages PROPERTIES LABELS integration)
# The whole chain on a tiny session (8 cameras, three short takes), stages side by side: the pipeline run of
# the ThreadSanitizer build (./run.sh tsan), where the full pipeline test would take a quarter of an hour.
add_test(NAME cli.PipelineRunsATinySessionSideBySide COMMAND ${expect_exit} 0 "pipeline: [0-9]+ stages, 0 failed"
         $<TARGET_FILE:mocap> pipeline --scenario ${CMAKE_SOURCE_DIR}/tools/tiny_session_scenario.json --threads 2
         --out ${CMAKE_BINARY_DIR}/test-scratch/tiny-pipeline)
set_tests_properties(cli.PipelineRunsATinySessionSideBySide PROPERTIES LABELS integration)
# SIGKILL at 50 random points and SIGINT at 10 leave only complete outputs; a killed pipeline resumes.
add_test(NAME cli.OutputsSurviveKillsAndThePipelineResumes COMMAND ${CMAKE_SOURCE_DIR}/tools/interrupt_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/interrupt)
set_tests_properties(cli.OutputsSurviveKillsAndThePipelineResumes PROPERTIES LABELS integration)
# The pipeline's report opens in headless Chromium with every figure rendered; the screenshot is kept in
# test-scratch/report/report.png.
add_test(NAME cli.ReportOpensInHeadlessChromium COMMAND ${CMAKE_SOURCE_DIR}/tools/report_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/report)
set_tests_properties(cli.ReportOpensInHeadlessChromium PROPERTIES LABELS integration)
add_test(NAME cli.CalibrateSubjectAndIkWriteTheirOutputs COMMAND ${CMAKE_SOURCE_DIR}/tools/ik_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/ik)
set_tests_properties(cli.CalibrateSubjectAndIkWriteTheirOutputs PROPERTIES LABELS integration)
add_test(NAME cli.ReconstructNamesMarkersWithAModel COMMAND ${CMAKE_SOURCE_DIR}/tools/reconstruct_labelling_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/reconstruct-labelling)
set_tests_properties(cli.ReconstructNamesMarkersWithAModel PROPERTIES LABELS integration)
add_test(NAME cli.ConvertKeepsCountsOnRealFiles COMMAND ${CMAKE_SOURCE_DIR}/tools/convert_test.sh $<TARGET_FILE:mocap>
         ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-scratch/convert)
set_tests_properties(cli.ConvertKeepsCountsOnRealFiles PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli.CalibrateChessboardOnRealImages COMMAND ${CMAKE_SOURCE_DIR}/tools/calibrate_chessboard_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-scratch/calibrate-chessboard)
set_tests_properties(cli.CalibrateChessboardOnRealImages PROPERTIES SKIP_RETURN_CODE 77 LABELS integration)
add_test(NAME cli.InfoPrintsLabelsThatAreNotUtf8 COMMAND ${CMAKE_SOURCE_DIR}/tools/info_non_utf8_test.sh $<TARGET_FILE:mocap>
         ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-scratch/info-non-utf8)
set_tests_properties(cli.InfoPrintsLabelsThatAreNotUtf8 PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli.ImportCalibReadsQualisysAndToml COMMAND ${CMAKE_SOURCE_DIR}/tools/import_calib_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-scratch/import-calib)
set_tests_properties(cli.ImportCalibReadsQualisysAndToml PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli.ExportCalibWritesTomlAndOpenCvYaml COMMAND ${CMAKE_SOURCE_DIR}/tools/export_calib_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-scratch/export-calib)
set_tests_properties(cli.ExportCalibWritesTomlAndOpenCvYaml PROPERTIES SKIP_RETURN_CODE 77)
# mocap allpairs on HDM05 in one process and under mpirun -np 2: equal matrices. Skipped (77) without mpirun
# or the data.
add_test(NAME cli.AllpairsUnderMpirunEqualsOneProcess COMMAND ${CMAKE_SOURCE_DIR}/tools/allpairs_mpi_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-scratch/allpairs)
set_tests_properties(cli.AllpairsUnderMpirunEqualsOneProcess PROPERTIES SKIP_RETURN_CODE 77 LABELS integration)
# The viewer in headless Chromium on a small pipeline output, served (with the server's path and loopback
# checks) and exported; screenshots in test-scratch/viewer. Skipped (77) only without chromium.
add_test(NAME cli.ViewerPlaysTheDemoInHeadlessChromium COMMAND ${CMAKE_SOURCE_DIR}/tools/viewer_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_BINARY_DIR}/test-scratch/viewer)
set_tests_properties(cli.ViewerPlaysTheDemoInHeadlessChromium PROPERTIES SKIP_RETURN_CODE 77 LABELS integration)
add_test(NAME cli.ViewerShowsRealFilesInHeadlessChromium COMMAND ${CMAKE_SOURCE_DIR}/tools/viewer_real_data_test.sh
         $<TARGET_FILE:mocap> ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-scratch/viewer-real-data)
set_tests_properties(cli.ViewerShowsRealFilesInHeadlessChromium PROPERTIES SKIP_RETURN_CODE 77 LABELS integration)
