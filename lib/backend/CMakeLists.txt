hvio_add_module(backend
  SOURCES backend_params.cpp marginalization.cpp pixel_deviation.cpp pixel_deviation_params.cpp
          reprojection_factors.cpp sliding_window.cpp
  DEPENDS hvio::init)
