pybind11_add_module(_core MODULE
  module.cpp
  export_particles.cpp
  export_walls.cpp
  export_links.cpp
  export_run.cpp
  export_models.cpp
  export_io.cpp
)
target_link_libraries(_core PRIVATE gbm_core)
install(TARGETS _core LIBRARY DESTINATION gbmpp)
