# Unit tests of the firmware spine: calib core (attitude, mounting, factory), the text and
# NMEA layers, the line reader, the parameter store (power-loss), the output sentences, the
# command set driven through the real main loop, and the replay's log parser.
compass_unit_test(test_attitude test_attitude.c)
compass_unit_test(test_mounting test_mounting.c)
compass_unit_test(test_factory test_factory.c)
