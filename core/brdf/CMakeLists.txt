urushi_module(brdf
  SOURCES
    brdf_source.cpp
    clear_coat.cpp
    comparison_tables.cpp
    furnace.cpp
    grid_search.cpp
    merl.cpp
    models.cpp
    presets.cpp
    specular_frame_table.cpp
    table_error.cpp
    table_file.cpp
    table_grid.cpp
  DEPENDS urushi::base glm::glm)
