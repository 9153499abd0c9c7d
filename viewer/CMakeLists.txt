dc_add_module(dc_viewer DEPS dc_xray dc_volume_gl dc_volume PkgConfig::GLFW)
