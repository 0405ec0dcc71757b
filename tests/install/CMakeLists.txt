# The out-of-tree example (examples/my_law) built against the installed
# package and flown on paper_delta through the launcher (label multiprocess:
# real processes; DDS domain 204).
add_test(NAME Install.ExampleLawBuildsAgainstTheInstalledTreeAndFlies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_installed_example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 204)
set_tests_properties(Install.ExampleLawBuildsAgainstTheInstalledTreeAndFlies PROPERTIES LABELS multiprocess TIMEOUT 600)
