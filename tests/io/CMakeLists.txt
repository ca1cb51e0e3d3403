hvio_add_test(test_io
  SOURCES test_asl_dataset.cpp test_config.cpp test_csv.cpp test_json.cpp test_damaged_inputs.cpp
          test_nmea.cpp test_sensor_yaml.cpp test_staged_directory.cpp
  DEPENDS hvio::io)
