# Slurm support: the parts that need no cluster (unit), and the CLI and the service on a real
# one-node Slurm cluster each test starts for itself (tests/slurm/slurm_cluster.sh: munged,
# slurmctld, slurmd on free ports in a temp dir), so they are safe under `ctest -j2` (e2e).
mcb_add_test(mcb_slurm_unit_tests
  slurm/slurm_parsing_test.cpp
  slurm/slurm_store_test.cpp
  LIBS mcb_server
)
target_include_directories(mcb_slurm_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/server)

mcb_add_test(mcb_slurm_cli_tests
  slurm/slurm_shard_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
)
add_dependencies(mcb_slurm_cli_tests mcbench)

mcb_add_test(mcb_slurm_cluster_tests
  slurm/slurm_cli_test.cpp
  slurm/slurm_service_test.cpp
  LIBS mcb_server_test_support nlohmann_json::nlohmann_json
  LABELS e2e
)
add_dependencies(mcb_slurm_cluster_tests mcbench)
