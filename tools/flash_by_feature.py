#!/usr/bin/env python3
"""Flash bytes of the product image by feature, from the linker map.

    tools/flash_by_feature.py build/arm/targets/stm32l431/firmware.map

Run it on a build without LTO (the LTO image's map charges everything to its ltrans
partitions): every input section the linker placed in .isr_vector, .text, .rodata, .ARM.exidx or .data
(the .data initialisers are flash too) is charged to its object file, and each object file
to one feature by its source name (FEATURES below; libraries by archive member). Prints a
Markdown table (docs/benchmarks.md, "What each feature costs"). Alignment padding between
sections is not charged, so the total is a few hundred bytes under the image size.
"""
import re
import sys

# (feature, regex on the object path); first match wins.
FEATURES = [
    ("factory solve, session and commands (issue 9)", r"factory_(solve|session|code)|commands_factory"),
    ("NMEA 2000 / CAN node (issue 14)", r"n2k_|app_can|commands_can|bxcan|config_v1"),
    ("sensor drivers, SPI, EXTI, DMA RX (issue 15)", r"hal/drivers|drivers\.a|mmc5983ma|adxl355|sensor_board|spi1|board_sensors|dma_rx_ring"),
    ("WMM2025 on the device", r"wmm"),
    ("attitude estimator (issue 13)", r"attitude_estimator|angle_tracker|attitude_output"),
    ("on-site calibration: space fits, rotation, prediction", r"cal_space|cal_solve_job|ellipsoid_fit|cal_rotation|cal_predict|cal_coverage|cal_quality|linalg"),
    ("on-site calibration: plane modes, deviation", r"cal_plane|cal_ellipse|cal_deviation|cal_session_plane"),
    ("on-site calibration: session and commands", r"cal_session|commands_cal|onsite_"),
    ("hardening: screening, status, records (issue 11)", r"sample_screen|status_judge|commands_status|unlock_backoff"),
    ("core: main loop, pipeline, sentences, commands, store", r"factory_record|firmware/|app\.c|app_|sample_path|output_|sentence|commands|nmea|reply|text|config|param_store|crc32|line_reader|time_div|build_id|decl_"),
    ("core math: attitude, mounting, corrections, vectors, trig", r"calib/|attitude|mounting|rotation|vec3|compass_correct|onsite_correction|factory_correction|field_geometry|trig"),
    ("board: startup, clock, timebase, USART, flash, watchdog", r"targets/|startup|clock|timebase|usart2|flash_nv|iwdg|board_hal|main\.c|byte_ring"),
    ("libm (float functions)", r"libm\.a|lib_a-[ewks]f_|lib_a-sf_"),
    ("libc / libgcc (string, compiler helpers)", r"libc\.a|libc_nano\.a|libgcc\.a|lib_a-"),
]

KEEP = (".isr_vector", ".text", ".rodata", ".ARM.exidx", ".ARM.extab", ".data")


def parse(path):
    sizes = {}
    out_section = None
    pending = None
    for line in open(path, errors="replace"):
        m = re.match(r"^(\.\S+)\s", line)
        if m and not line.startswith(" "):
            out_section = m.group(1)
            continue
        if line.startswith("/DISCARD/"):
            out_section = None
        if out_section not in KEEP:
            continue
        m = re.match(r"^ (\.\S+|\*fill\*|COMMON)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$", line)
        if m:
            if m.group(1) != "*fill*":
                sizes[m.group(4).strip()] = sizes.get(m.group(4).strip(), 0) + int(m.group(3), 16)
            pending = None
            continue
        m = re.match(r"^ (\.\S+)$", line.rstrip("\n"))
        if m:
            pending = m.group(1)
            continue
        if pending:
            m = re.match(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$", line)
            if m:
                obj = m.group(3).strip()
                sizes[obj] = sizes.get(obj, 0) + int(m.group(2), 16)
            pending = None
    return sizes


def main():
    sizes = parse(sys.argv[1])
    by = {}
    other = {}
    for obj, n in sizes.items():
        for name, rx in FEATURES:
            if re.search(rx, obj):
                by[name] = by.get(name, 0) + n
                break
        else:
            other[obj] = n
    total = sum(sizes.values())
    print("| feature | flash bytes |")
    print("| --- | ---: |")
    for name, _ in FEATURES:
        if by.get(name):
            print("| %s | %d |" % (name, by[name]))
    if other:
        print("| other (%s) | %d |" % (", ".join(sorted(other))[:60], sum(other.values())))
    print("| total charged (image less alignment padding) | %d |" % total)


if __name__ == "__main__":
    main()
