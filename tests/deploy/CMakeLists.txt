# Deploy tier (label deploy): processes across "hosts" (network namespaces on
# a Linux bridge, each process with a private IPC namespace and /dev/shm), the
# container image and compose. Shell scripts: they skip with the reason
# printed (exit 77, reported by ctest as Skipped) where they cannot run (not
# root, no namespaces, no Docker daemon), never pass silently.
# DDS domain ids 217, 219-232 (219-227 taken; 228, 231, 232: the stack tests below; 229: tests/mcap;
# deploy/measure_discovery.sh uses 230; 217: deploy/identity_check.sh).
set(SWARM_DEPLOY_TESTS
  "netns_three_hosts\;219\;three_hosts"
  "netns_shared_ip_private_shm\;220\;shared_ip"
  "netns_local_private_shm\;221\;local_private_shm"
  "netns_no_multicast_peers\;222\;no_multicast"
  "netns_discovery_server\;223\;discovery_server"
  "netns_link_cut\;224\;link_cut"
  "netns_deployment_file\;226\;deployment"
  "netns_peers_crowded_hosts\;227\;peers_crowded")
foreach(entry ${SWARM_DEPLOY_TESTS})
  list(GET entry 0 name)
  list(GET entry 1 domain)
  list(GET entry 2 case)
  add_test(NAME deploy_${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_netns_swarm.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${domain} ${case})
  set_tests_properties(deploy_${name} PROPERTIES LABELS deploy SKIP_RETURN_CODE 77 TIMEOUT 420)
endforeach()
# Lockstep on one emulated host and split over four: the same states to the
# last bit (docs/deployment.md, "Identical across hosts").
add_test(NAME deploy_netns_identical_across_hosts COMMAND ${PROJECT_SOURCE_DIR}/deploy/identity_check.sh
         ${PROJECT_SOURCE_DIR}/deploy/scenarios/paper_delta.yaml --duration 20 --domain 217
         --build-dir ${PROJECT_BINARY_DIR} --out ${PROJECT_BINARY_DIR}/test_runs/deploy_identity)
set_tests_properties(deploy_netns_identical_across_hosts PROPERTIES LABELS deploy SKIP_RETURN_CODE 77 TIMEOUT 420)
# Realtime: alone on the machine, so that other tests do not stall its clock.
set_tests_properties(deploy_netns_link_cut PROPERTIES RUN_SERIAL TRUE)
add_test(NAME deploy_container_compose_paper_delta COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_container.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 225)
set_tests_properties(deploy_container_compose_paper_delta PROPERTIES LABELS deploy SKIP_RETURN_CODE 77 TIMEOUT 900)
# The swarm as a Docker swarm stack (deploy/stack_for.sh) on dockerd engines in
# network namespaces (tests/deploy/test_stack.sh). Each stack's DDS traffic
# stays on an internal overlay inside the test's own namespaces; the domain id
# also names those namespaces (qsk<domain>-h<i>). Serial: several engines and
# a realtime case on 2 cores. The multinode lockstep and lockstep_kill cases
# are run by hand (docs/deployment.md, "Docker Swarm"); restart already places
# the agents on two worker engines.
set(SWARM_STACK_TESTS "lockstep\;228" "security\;231" "restart\;232")
foreach(entry ${SWARM_STACK_TESTS})
  list(GET entry 0 case)
  list(GET entry 1 domain)
  add_test(NAME deploy_stack_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_stack.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${domain} ${case})
  set_tests_properties(deploy_stack_${case} PROPERTIES LABELS deploy SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
endforeach()
