# MCAP export (deploy/export_mcap.sh): the file read back with @mcap/core and
# Foxglove's ROS 2 decoders, compared with the CSV files. Node and npm
# packages (deploy/setup_mcap.sh); skipped (77) without them. The flight case
# flies paper_delta for 4 s in lockstep on DDS domain 229.
add_test(NAME mcap_export_fixture COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_export_mcap.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} fixture)
set_tests_properties(mcap_export_fixture PROPERTIES LABELS functional SKIP_RETURN_CODE 77 TIMEOUT 60)
add_test(NAME mcap_export_flight COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_export_mcap.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} flight 229)
set_tests_properties(mcap_export_flight PROPERTIES LABELS multiprocess SKIP_RETURN_CODE 77 TIMEOUT 300)
