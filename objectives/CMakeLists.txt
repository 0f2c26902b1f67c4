add_library(smctune_objectives metrics.cpp lane_metrics.cpp metric_residuals.cpp evaluate.cpp cost.cpp checks.cpp
                               design_metrics.cpp aggregate.cpp sensitivity_math.cpp
                               sensitivity_study.cpp)
add_library(smctune::objectives ALIAS smctune_objectives)
# The lane fold's clones (AVX-512, AVX2, baseline) must compute MetricAccumulator's operations
# exactly: no multiply-add contraction.
# -fno-trapping-math: GCC threads the lane loop's selects into branches and then cannot
# if-convert a floating-point operation that may trap, so the loop would not vectorise; no
# operation changes (the lanes equal the scalar accumulator bit for bit: tested).
set_source_files_properties(lane_metrics.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-fno-trapping-math")
smctune_export_library(smctune_objectives objectives)
target_link_libraries(smctune_objectives PUBLIC smctune::core)
