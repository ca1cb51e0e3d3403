hvio_add_module(frontend
  SOURCES corner_detector.cpp feature_tracker.cpp frontend_params.cpp klt.cpp
  DEPENDS hvio::io opencv_imgproc opencv_video opencv_calib3d)
