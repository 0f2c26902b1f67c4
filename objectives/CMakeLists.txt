add_library(smctune_objectives metrics.cpp metric_residuals.cpp evaluate.cpp cost.cpp checks.cpp
                               design_metrics.cpp aggregate.cpp sensitivity_math.cpp
                               sensitivity_study.cpp)
add_library(smctune::objectives ALIAS smctune_objectives)
smctune_export_library(smctune_objectives objectives)
target_link_libraries(smctune_objectives PUBLIC smctune::core)
