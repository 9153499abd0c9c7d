# The viewer's GL and GLFW code: the render-context interface with its GLFW window and OSMesa
# implementations, and the presenter. The rest of viewer/ builds on it and includes no GL or
# GLFW header; GLFW is linked here only.
dc_add_module(dc_viewer_gl DEPS dc_volume_gl dc_volume TEST_DEPS PkgConfig::GLFW)
target_link_libraries(dc_viewer_gl PRIVATE PkgConfig::GLFW)
