#!/usr/bin/env python3
"""memory_report.py — the product image's memory figures, from the build itself, so that
docs/ can quote one table instead of drifting numbers.

    tools/memory_report.py --elf firmware.elf --sizes memory_sizes.c.obj --stack-report OUT.txt

Prints a Markdown table: flash used by the image (code + constants + .data initialisers)
against its image budget (the linker script's _image_budget, read from the ELF), static RAM (.data + .bss), the reserved stack, the target's sizes
of struct app, struct cal_session and struct compass_model (nm -S of an object compiled
with the image's flags), and the worst-case stack (tools/stack_report.py's output).
"""
import argparse
import re
import subprocess
import sys


def sections(elf, size_tool):
    out = subprocess.run([size_tool, "-A", "-d", elf], capture_output=True, text=True, check=True).stdout
    sec = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[0].startswith(".") and parts[1].isdigit():
            sec[parts[0]] = int(parts[1])
    return sec


def symbol_sizes(obj, nm):
    out = subprocess.run([nm, "-S", obj], capture_output=True, text=True, check=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[3].startswith("memory_sizeof_"):
            sizes[parts[3][len("memory_sizeof_"):]] = int(parts[1], 16)
    return sizes


def linker_symbol(elf, nm, name):
    """The value of an absolute linker-script symbol (e.g. _image_budget), or None."""
    out = subprocess.run([nm, elf], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        f = line.split()
        if len(f) == 3 and f[2] == name:
            return int(f[0], 16)
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--sizes", required=True, help="object file with memory_sizeof_* arrays")
    ap.add_argument("--stack-report", required=True, help="output of tools/stack_report.py")
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--budget", type=int, default=None,
                    help="image budget in bytes (default: the linker script's _image_budget)")
    a = ap.parse_args()
    if a.budget is None:
        a.budget = linker_symbol(a.elf, a.nm, "_image_budget") or 64 * 1024

    sec = sections(a.elf, a.size)
    flash = sum(sec.get(s, 0) for s in (".isr_vector", ".text", ".ARM.extab", ".ARM.exidx", ".data"))
    static_ram = sec.get(".data", 0) + sec.get(".bss", 0)
    stack = sec.get(".stack", 0)
    sizes = symbol_sizes(a.sizes, a.nm)
    report = open(a.stack_report).read()
    worst = re.search(r"upper bound, every handler nested on the deepest main-thread point: (\d+) bytes", report)
    main_path = re.search(r"main thread \(Reset_Handler\): worst path (\d+) bytes", report)
    if not worst or not main_path or not sizes:
        print("memory_report: could not read the stack report or the sizes object", file=sys.stderr)
        return 1

    rows = [
        ("flash: image (code, constants, .data initialisers)", f"{flash} B", f"{100.0 * flash / a.budget:.1f} % of {a.budget // 1024} KiB budget"),
        ("RAM: static (.data + .bss)", f"{static_ram} B", ""),
        ("RAM: stack reserved", f"{stack} B", ""),
        ("RAM: total", f"{static_ram + stack} B", ""),
        ("struct app", f"{sizes.get('app', 0)} B", "all firmware state"),
        ("struct cal_session", f"{sizes.get('cal_session', 0)} B", "inside struct app"),
        ("struct factory_session", f"{sizes.get('factory_session', 0)} B", "inside struct app (32 positions, solve scratch)"),
        ("struct compass_model", f"{sizes.get('compass_model', 0)} B", "inside struct app"),
        ("struct output_accum", f"{sizes.get('output_accum', 0)} B", "inside struct app"),
        ("stack: worst main-thread path", f"{main_path.group(1)} B", ""),
        ("stack: every handler nested on it", f"{worst.group(1)} B", f"{100.0 * int(worst.group(1)) / stack:.0f} % of the reserved stack" if stack else ""),
    ]
    print("| quantity | bytes | note |")
    print("| --- | ---: | --- |")
    for name, value, note in rows:
        print(f"| {name} | {value} | {note} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
