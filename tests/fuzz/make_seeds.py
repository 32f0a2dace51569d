#!/usr/bin/env python3
"""Writes the seed corpora tests/fuzz/corpus/<target>/ (committed; re-run after changing
the input formats of the fuzz targets). Seeds are small valid inputs that reach each part
of the code, for the fuzzer to mutate."""
import base64
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def nmea(body):
    x = 0
    for c in body.encode():
        x ^= c
    return f"${body}*{x:02X}"


# serial: command sessions (with and without checksums), line errors.
serial = {
    "config": ["$PMCL,SET,RATE,5", "$PMCL,SET,OUTPUT,HDG,HDT,HDM,XDR,HPR,RAW,TMP", "$PMCL,GET,OUTPUT",
               "$PMCL,SET,MOUNT,+Z,-X", "$PMCL,GET,MOUNT", "$PMCL,SET,BAUD,115200", "$PMCL,SET,FILTER,0.5",
               "$PMCL,SET,DISTURB,4,2", "$PMCL,SAVE", "$PMCL,INFO", "$PMCL,GET,DISTURB"],
    "decl": ["$PMCL,SET,DECL,-12.5", "$PMCL,GET,DECL", "$PMCL,SET,DECL,AUTO,45.5,-122.7,120,2026-12-12",
             "$PMCL,GET,DECL", "$PMCL,SET,DECL,OFF"],
    "factory": ["$PMCL,FACTORY,UNLOCK,WRONG", "$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,FACTORY,SET,MAG_GAIN,1.1,0.9,1.05",
                "$PMCL,FACTORY,GET,MAG_ALIGN", "$PMCL,FACTORY,SAVE", "$PMCL,FACTORY,CODE,K9", "$PMCL,FACTORY,LOCK"],
    "cal": ["$PMCL,CAL,START,SPACE_POINTS", "$PMCL,CAL,POINT", "$PMCL,CAL,END", "$PMCL,CAL,SAVE",
            "$PMCL,CAL,ABORT", "$PMCL,CAL,CLEAR", "$PMCL,GET,CAL"],
    "checksums": [nmea("PMCL,GET,RATE"), nmea("PMCL,SET,RATE,2"), "$PMCL,GET,RATE*00", "$PMCL,GET,RATE*zz"],
    "errors": ["PMCL,GET", "$", "$PMCL", "$PMCL,,,,", "$" + "A" * 100, "$PMCL,SET,RATE,1e400", "$PMCL,\x01"],
    # The fuzzer's finding (text_parse_float read past its table of exact powers): numbers
    # that overflow while more than 10 decades are left to scale by.
    "decl_overflow": ["$PMCL,SET,DECL,AUTO,77.5,-122.E62,7C,LFFO", "$PMCL,SET,DECL,1e99", "$PMCL,SET,FILTER,5e58"],
}
for name, lines in serial.items():
    write("serial", name, "\r\n".join(lines) + "\r\n")
# The fuzzer's second finding, as it found it (a harness assumption, not a firmware fault):
# a solve job's backlog in the receive ring held a line that started another job, so the
# check's GET,RATE waited behind it. fuzz_serial.c now reads the backlog first.
write("serial", "backlog_starts_a_job", base64.b64decode(
    "JFBNQ0wsQ0FMQ0FMDQoNCiRQSU5UDQp/E+wb9FUAAPQb7BNTLExDRSxBTkQNCiRQTUNMLENBTCwsQwokUE1DTCxD"
    "QUwsRU5EDQokUE1DTCxDQUwsJEwsRSwsQwokUE1DTCxDQUwsRU5EDQokUE1DTCxDQUwsLENNQ0wsQ0FMLCxDCiRQ"
    "TUNMLENBTCxFTkT//1T0G+zor7y+TCwsQ0FMDQoNCiRQSU4KCgoKCgoKCgoKCgoKCgoKCgoKCgoKCgoKClQNCiRQ"
    "TUNMLENBTCxFTkQNJFBNQ0wsQ0FMLFNUQVJULFBMQU5FX0NJUkNMRQ1BTCxFTkT//1T0G+wTUENBTCwsQ0FMDQoN"
    "CiRQSU4KCgoKCgoKCgoKCgoKCgoKCgoKCgoKCgoKClQNCiRQQ0NMLENBTCxFTkQNJFBNQ0wsQ0FMLFNUQVJULFBM"
    "QU5FX0NJUkNMRQ0KJFBNSENYRFJDTCxDQUwsUE9JTlQsQ0FMLFBPSU5TQyyXCiRQTUNMLFNFVCxNT1VOVCwwOQ0x"
    "l5eXl5eXJFBNQ0wsUywNCgAAAAAAAABFVFNUQVJUVChERUNMDQokUE1DTCxTRVQsREVDTCxBVVRPLDE1LjUsLTEy"
    "Mi43LDEyMCwyMDIzLTAyLTEyDQoAAAAAJFBNQ0wsR0VULEUqTFRFOzINCiT/fgokUE1QQUNFX0ZUUwoNJFBATUNM"
    "LENBTCxQT0lOVCwzNzlIl5eXl5ckUE0sQ0FMQ0FMDQoNCiRQSU5UDQokUE1DTP//VPQb7BNTLExDRSxBTkQNCiRQ"
    "TUNMLEMsSERULCRMLEVORA0KJFBNQ7tMLENBTCwsQUwsTSxQQ0MKJEwsQ0FMLEVORA0KJFBNQ0wsQ0FMLCxDS0NM"
    "LENBTCwsQwokUE1DTCxDQUwsRU5E//9U9BvsSERNQUwsLENBTA0KDQokUElOCgoKCgoKCgoKCgoKCgoKCgoKCgoK"
    "CgoKCgpUDQokUE1DTCxDQUwsRUMslwokUE1DTCxTRVQsTU9VTlQsMTUNMZeXl5dDTEUNCiRQTUhDWERSQ0wsQ0FM"
    "LFBPSU5ULENBTCxQT0lOU0MslwokUE1DTCxTRVQsTU9VTlQsMDUNMZeXl5eXlyRQTSxDQUxDQUwNCg0KJFBJTlQN"
    "CiRQTUNM//9U9BvsE1MsTENFLEFORA0KJFBNQ0wsQ0FMLCxDCiRQTUNMLENBTCxFTkQNCiRQTUNMLENBTCwsQwok"
    "UE1DTCxDQUwsRU5EDQokUE1DTCxDQUwsLENNQ0wsQ0FMLE5EDSRQTUNMLENBTCxTVEFSVCxQTEFORV9DSVJDTEUN"
    "CiRQTUhDWERSQ0wsQ0FMLFBPSU5ULENBTCxQT0lOU0MslwokUE1DTCxTRVQsTU9VTlQsMDkNMZdJTgoKCgoKCgpD"
    "TCxTLEwsVA0KDU0kTCxHCkVDN0VULFJBVEUsNQ0KJFBNQ0wsU0VULE9VVFBVVCxIREcsSERULEhEVCwkTCxFTkQN"
    "CiRQTUO7TCxDPz8/Pz8/Pz8/Pz8/Pz8/Pz8/Pz8/Pz8/Pz8/Pz8/Pz9BTCwsQUwsTSxQQ0MKJEwsQ0FMLEVORA0K"
    "JFBNQ0wsQ0FMLCxDTUNMLENBTCwsQwokUE1DTCxDQUwsRU5E//9U9BvsSERNQUwsLENBTA0KDQokUElOCgoKCgoK"
    "CgoKCgoKCgoKCgoKCgoKCgoKCgpUDQokUE1DTCxDQUwsRU5EDSRQTUNMLENBTCxTVEFSVCxQTEFORV9DSVJDTEUN"
    "CiRQTUhDWERSQ0wsQ0FMLFBPSU5ULENBTCxQT0lOU0MslwokUE1DTCxTRVQsTU9VTlQsMDUNMZeXl5eXlyRQTSxD"
    "QUxDQUwNCg0KJFBJTlQNCiRQTUNM//9U9BvsE1MsTENFLEFORA0KJFBNQ0wsQyxDCiRQTUNMLEMNCg0KJElOClAK"
    "CklSLA=="))

# log_parser: the ICD §2 log in several shapes.
hdr = "t_s,mag_x_uT,mag_y_uT,mag_z_uT,acc_x_g,acc_y_g,acc_z_g,temp_C"
rows = [f"{0.02 * i:.2f},{20 + i * 0.1:.3f},-3.25,40,0.01,-0.02,0.999,21.5" for i in range(1, 8)]
write("log_parser", "standard", "# comment\n" + hdr + "\n" + "\n".join(rows) + "\n")
write("log_parser", "reordered", "note,acc_z_g,temp_C,mag_z_uT,t_s,acc_x_g,mag_y_uT,extra,acc_y_g,mag_x_uT\n"
      "x,1.0,25,43,5.5,0.1,-2,y,0.2,19\nx,1.0,25,43,5.4,0.1,-2,y,0.2,19\r\n")
write("log_parser", "bad_rows", hdr.replace(",temp_C", "") + "\n0.1,1,2,3,0,0,1\n0.2,nan,2,3,0,0,1\n0.3,1,2\n"
      "0.25,1,2,3,0,0,1\n0.4,1e400,2,3,0,0,1\n0.5,  1,2,3,0,0,1\n")
write("log_parser", "bad_header", "time,mx,my,mz\n1,2,3,4\n")

# records: raw images and CRC-valid mutated records (see fuzz_records.c).
write("records", "blank", b"\x00")
write("records", "raw_zeros", b"\x00" + b"\x00" * 100)
write("records", "raw_header", b"\x00" + struct.pack("<IHHII", 0x4C434D50, 0x0C03, 1, 1, 56) + b"\x11" * 64)
write("records", "factory", b"\x01\x00")
write("records", "factory_code", b"\x01\x00" + bytes([90, 0x20]))
write("records", "onsite_none", b"\x02\x00")
write("records", "onsite_space", b"\x02\x05" + bytes([60, 0xFF, 61, 0x7F]))
write("records", "config", b"\x03\x00")
write("records", "config_auto", b"\x03\x01" + bytes([48, 0xFF, 49, 0xFF, 50, 0x7F, 51, 0x7F]))

# cal_session: programs of one-byte operations (see fuzz_cal_session.c).
def hold(n, yaw, pitch, roll):
    return bytes([0x80 | (n & 0x3F), yaw & 0xFF, pitch & 0xFF, roll & 0xFF])


prog = bytes([0])  # START,SPACE_POINTS
atts = [(0, 128, 0), (64, 128, 0), (128, 128, 0), (192, 128, 0), (32, 164, 0), (96, 92, 0), (160, 128, 36),
        (224, 128, 220), (0, 178, 21), (128, 78, 235), (64, 149, 85), (192, 107, 171), (0, 128, 128)]
for y, p, r in atts:
    prog += hold(20, y, p, r) + bytes([4]) + hold(63, y, p, r)
prog += bytes([6, 7, 10])
write("cal_session", "space_points", prog)
prog = bytes([2]) + b"".join(hold(8, y, 128, 0) for y in range(0, 256, 4)) + bytes([6, 7])
write("cal_session", "plane_circle", prog)
raw = struct.pack("<7f", 20.0, -3.0, 40.0, 0.0, 0.0, 1.0, 21.0) + b"\x07"
nan = struct.pack("<7f", math.nan, math.inf, -math.inf, 1e30, -1e30, 0.0, math.nan) + b"\x1f"
write("cal_session", "raw_samples", bytes([1]) + (bytes([0x40]) + raw) * 4 + (bytes([0x41]) + nan) * 4 + bytes([6, 8, 9]))
