hvio_add_module(io
  SOURCES asl_files.cpp asl_reader.cpp asl_writer.cpp atomic_file.cpp config.cpp csv.cpp json.cpp
          nmea.cpp sensor_yaml.cpp staged_directory.cpp yaml_util.cpp
  DEPENDS hvio::core yaml-cpp spdlog::spdlog opencv_imgcodecs)
