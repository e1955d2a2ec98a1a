add_executable(bench_modal modal.c)
target_link_libraries(bench_modal PRIVATE flapfe::flapfe PkgConfig::FLAPFE_LAPACKE m)
target_compile_options(bench_modal PRIVATE ${FLAPFE_WARNINGS})
add_custom_target(bench DEPENDS bench_modal
  COMMAND bench_modal
  COMMENT "Running the modal benchmark")
