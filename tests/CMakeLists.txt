find_package(GTest REQUIRED)
include(GoogleTest)
# One build target per ctest label, so a tier can be built alone (e.g. by
# deploy/sanitize.sh, whose instrumented builds of the whole tree are slow):
#   cmake --build build --target tier_unit tier_functional
foreach(tier unit closedloop functional multiprocess)
  add_custom_target(tier_${tier})
endforeach()
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(deploy)
add_subdirectory(campaign)
add_subdirectory(security)
add_subdirectory(browser)
add_subdirectory(interop)
add_subdirectory(mcap)
add_subdirectory(install)
