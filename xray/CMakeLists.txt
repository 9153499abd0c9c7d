dc_add_module(dc_xray DEPS dc_volume Boost::headers Threads::Threads)
