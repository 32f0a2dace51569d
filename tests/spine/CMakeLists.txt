# Unit tests of the firmware spine: calib core (attitude, mounting, factory), the text and
# NMEA layers, the line reader, the parameter store (power-loss), the output sentences, the
# command set driven through the real main loop, and the replay's log parser.
compass_unit_test(test_attitude test_attitude.c)
compass_unit_test(test_mounting test_mounting.c)
compass_unit_test(test_factory test_factory.c)
compass_firmware_test(test_text test_text.c)
compass_firmware_test(test_nmea test_nmea.c)
target_link_libraries(test_nmea PRIVATE compass_test_support)
compass_firmware_test(test_line_reader test_line_reader.c)
compass_firmware_test(test_param_store test_param_store.c)
target_link_libraries(test_param_store PRIVATE compass_test_support)
compass_firmware_test(test_sentences test_sentences.c)
target_link_libraries(test_sentences PRIVATE compass_test_support)
compass_firmware_test(test_commands test_commands.c)
target_link_libraries(test_commands PRIVATE compass_test_support)
compass_firmware_test(test_log_parser test_log_parser.c)
target_link_libraries(test_log_parser PRIVATE compass_replay)
compass_firmware_test(test_status test_status.c)
target_link_libraries(test_status PRIVATE compass_test_support)
compass_firmware_test(test_soak test_soak.c)
target_link_libraries(test_soak PRIVATE compass_test_support)
# memrchr is a GNU extension of the test host's libc (the firmware does not use it).
target_compile_definitions(test_soak PRIVATE _GNU_SOURCE)
