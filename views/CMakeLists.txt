# views/: VTK views of core's CPU snapshots (cascades, cone footprints). Knows VTK and core's
# snapshot structs, never a Vulkan handle or a window.
add_library(cs_views STATIC
  view.cpp
  cascade_view.cpp
  cone_view.cpp
  sh_lobe_view.cpp
  distance_field_view.cpp
)
target_include_directories(cs_views PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(cs_views PRIVATE ${CS_WARNINGS})
# cs_core only for its header-level snapshot structs and the CPU cone re-evaluation.
target_link_libraries(cs_views PUBLIC cs_core ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS cs_views MODULES ${VTK_LIBRARIES})
