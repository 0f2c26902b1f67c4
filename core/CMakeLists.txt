add_library(smctune_core
  plant.cpp disturbance.cpp reference.cpp surface.cpp reaching_law.cpp rbf.cpp observer.cpp
  differentiator.cpp integrator.cpp controller.cpp parameters.cpp parameters_doc.cpp scenario.cpp
  simulator.cpp limits.cpp plant_expression.cpp)
add_library(smctune::core ALIAS smctune_core)
smctune_export_library(smctune_core core)
target_link_libraries(smctune_core PUBLIC Eigen3::Eigen PRIVATE muparser::muparser)
