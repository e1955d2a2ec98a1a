foreach(b modal transient sweep)
  add_executable(bench_${b} ${b}.c)
  target_link_libraries(bench_${b} PRIVATE flapfe::flapfe PkgConfig::FLAPFE_LAPACKE m)
  target_compile_options(bench_${b} PRIVATE ${FLAPFE_WARNINGS})
endforeach()
target_compile_definitions(bench_sweep PRIVATE FLAPFE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_custom_target(bench DEPENDS bench_modal bench_transient bench_sweep
  COMMAND bench_modal
  COMMAND bench_transient
  COMMAND bench_sweep
  COMMENT "Running the benchmarks")
