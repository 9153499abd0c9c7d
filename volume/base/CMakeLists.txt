# The base library (namespace dc): the error type, formatting and the small helpers every layer
# uses. No rendering or image code, so the data half of study/ links it without OpenImageIO.
dc_add_module(dc_base DEPS Threads::Threads)
