find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB ROCKCUT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rockcut_tests ${ROCKCUT_TEST_SOURCES} ${ROCKCUT_ISA_CHECK_SOURCE})
target_link_libraries(rockcut_tests PRIVATE rockcut_analysis GTest::gtest_main)
target_include_directories(rockcut_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(rockcut_tests PRIVATE ROCKCUT_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
gtest_discover_tests(rockcut_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The campaign tests start the real executable (resume after SIGKILL, concurrent runs).
add_dependencies(rockcut_tests rockcut)
target_compile_definitions(rockcut_tests PRIVATE ROCKCUT_EXE="$<TARGET_FILE:rockcut>")
# The installed tree (cmake --install) runs a study from another directory.
add_test(NAME InstallTree.RunsAStudyFromAnotherDirectory
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(InstallTree.RunsAStudyFromAnotherDirectory PROPERTIES TIMEOUT 300)
# rockcut report's index.html: parsed, self-contained, rendered by chromium where installed.
add_test(NAME ReportHtml.OnePageEveryPlotInlineAndRendered
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_html.sh $<TARGET_FILE:rockcut>)
set_tests_properties(ReportHtml.OnePageEveryPlotInlineAndRendered PROPERTIES TIMEOUT 300)
# `rockcut replay-stop` on a whole cut's signals stops where the same cut with the target stopped.
add_test(NAME ReplayStop.TheOfflineStopIsTheCutsOwn
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_stop.sh $<TARGET_FILE:rockcut>)
set_tests_properties(ReplayStop.TheOfflineStopIsTheCutsOwn PROPERTIES TIMEOUT 300)
# Every VTK file `rockcut cut --snapshots` writes, read by VTK's own reader (skipped without python3-vtk9).
add_test(NAME Snapshots.EveryFileReadsInVtkWithTheCutsCounts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/snapshots_vtk.sh $<TARGET_FILE:rockcut>)
set_tests_properties(Snapshots.EveryFileReadsInVtkWithTheCutsCounts PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
# The cut command's mud flags reach the record by the names the docs give.
add_test(NAME CutFlags.TheMudOptionsReachTheRecord
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cut_flags.sh $<TARGET_FILE:rockcut>)
set_tests_properties(CutFlags.TheMudOptionsReachTheRecord PROPERTIES TIMEOUT 300)
