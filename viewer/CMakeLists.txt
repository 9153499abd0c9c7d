dc_add_module(dc_viewer DEPS dc_viewer_gl dc_xray dc_volume)
