dc_add_module(dc_volume_gl DEPS dc_volume PkgConfig::OSMESA)
