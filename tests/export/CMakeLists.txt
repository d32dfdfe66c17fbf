# `steplab export-qp`: flag validation, and the round trip export-qp ->
# solve-qp reproducing the controller's own solution (docs/benchmarks.md).
if(TARGET steplab AND TARGET steplab::qp)
  steplab_add_test(NAME test_export_flags SOURCES export_flags_test.cc DEPS)
  target_compile_definitions(test_export_flags PRIVATE STEPLAB_EXE="$<TARGET_FILE:steplab>")
  add_dependencies(test_export_flags steplab)

  # Runs closed loops with the IS-MPC QP every tick: seconds, longer under sanitizers.
  steplab_add_test(NAME test_export_roundtrip SOURCES export_roundtrip_test.cc
                   DEPS steplab::qp steplab::mat_io steplab::model nlohmann_json::nlohmann_json LABELS slow)
  target_compile_definitions(test_export_roundtrip PRIVATE STEPLAB_EXE="$<TARGET_FILE:steplab>")
  add_dependencies(test_export_roundtrip steplab)
endif()
