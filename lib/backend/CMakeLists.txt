hvio_add_module(backend
  SOURCES pixel_deviation_params.cpp
  DEPENDS hvio::init)
