#!/usr/bin/env python3
"""stack_report.py — worst-case stack of a bare-metal image, from what GCC writes.

    tools/stack_report.py build/arm [--elf build/arm/targets/stm32l431/firmware.elf]

Inputs (made by every compile with cmake/arm-none-eabi.cmake):
  *.su  (-fstack-usage)          the frame of each function we compile, and whether it is
                                 static, bounded-dynamic or dynamic;
  *.ci  (-fcallgraph-info=su)    the call graph of each translation unit with the same
                                 frame sizes, including "indirect call" placeholders.
Library code (newlib, libm, libgcc) has neither: its frames and calls are read from the
disassembly of the ELF (push / vpush / sub sp in the function, bl / b.w targets), which
over-estimates a function whose branches push differently.

Worst path = the deepest sum of frames over the call graph, from each root: Reset_Handler
(the main thread: startup, main, the firmware loop) and every exception handler the image
really implements. Indirect calls (the firmware's calls through struct hal and its command
tables) are resolved to the linked functions that nobody calls directly; below such a
target, a further indirect call is resolved only to those candidates that make no indirect
call themselves (the HAL callbacks). That over-approximates a two-level dispatch (command
table -> handler -> struct hal) and assumes no recursion through function pointers (a
cycle closing through an indirect call is cut). Direct recursion makes the bound infinite
and is reported as such.

The total bound adds, for each implemented handler, its worst path plus the exception
frame the core pushes (26 words with the FPU's lazy-stacking space + 1 alignment word),
as if every handler could nest on top of the deepest main-thread point. It is compared
with the image's _stack_size symbol (linker script) when present.

Exit status: 0, or 1 when the bound exceeds _stack_size (or --limit).
"""
import argparse
import os
import re
import subprocess
import sys

EXC_FRAME_BYTES = 26 * 4 + 4
INDIRECT = "__indirect_call"

NODE_RE = re.compile(r'^node: \{ title: "([^"]+)" label: "([^"]*)"(.*)\}$')
EDGE_RE = re.compile(r'^edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
BYTES_RE = re.compile(r"\\n(\d+) bytes \(([^)]*)\)")


def short(title):
    """'path/file.c:func' (a static function) -> 'func'; globals are already bare."""
    return title.rsplit(":", 1)[-1] if "/" in title else title


class Graph:
    def __init__(self):
        self.frame = {}       # title -> bytes
        self.kind = {}        # title -> static / dynamic,bounded / dynamic / disasm
        self.where = {}       # title -> file:line
        self.calls = {}       # title -> set of titles
        self.defined = set()  # titles with a frame from .ci (our code)

    def add_call(self, src, dst):
        self.calls.setdefault(src, set()).add(dst)


def lto_callgraphs(elf):
    """The LTO link's own call graphs (<elf>.ltrans<N>.ltrans.ci next to the image, written
    by the link-time code generation with -fstack-usage -fcallgraph-info=su), from this
    link (not older than the image by more than a minute); [] for an image built without
    LTO."""
    d, base = os.path.split(os.path.abspath(elf))
    t = os.path.getmtime(elf)
    return [os.path.join(d, f) for f in sorted(os.listdir(d))
            if f.startswith(base + ".ltrans") and f.endswith(".ci") and os.path.getmtime(os.path.join(d, f)) >= t - 60]


def read_callgraphs(build_dir, g, only=None):
    """Every .ci under build_dir, or only the files given (an LTO image's ltrans graphs)."""
    paths = list(only) if only else [os.path.join(root, f) for root, _, files in os.walk(build_dir)
                                     if "CompilerId" not in root for f in files if f.endswith(".ci")]
    for path in paths:
        with open(path, errors="replace") as fh:
            for line in fh:
                m = NODE_RE.match(line.strip())
                if m:
                    title, label = m.group(1), m.group(2)
                    b = BYTES_RE.search(label)
                    if b:
                        g.frame[title] = int(b.group(1))
                        g.kind[title] = b.group(2)
                        g.defined.add(title)
                        parts = label.split("\\n")
                        g.where[title] = parts[1] if len(parts) > 1 else ""
                    continue
                m = EDGE_RE.match(line.strip())
                if m:
                    g.add_call(m.group(1), m.group(2))


def read_disassembly(elf, objdump):
    """name -> (frame bytes, set of called names, has indirect call) for every function."""
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                         stdout=subprocess.PIPE, text=True).stdout
    funcs = {}
    cur = None
    head = re.compile(r"^[0-9a-f]+ <([^>]+)>:$")
    insn = re.compile(r"^\s*[0-9a-f]+:\s+(\S+)\s*(.*)$")
    for line in out.splitlines():
        m = head.match(line)
        if m:
            cur = m.group(1)
            funcs[cur] = [0, set(), False]
            continue
        m = insn.match(line)
        if not m or cur is None:
            continue
        op, args = m.group(1), m.group(2)
        base = op.split(".")[0]
        if base in ("push", "stmdb") and ("sp!" in args or base == "push"):
            regs = re.search(r"\{([^}]*)\}", args)
            if regs:
                funcs[cur][0] += 4 * count_regs(regs.group(1))
        elif base == "vpush":
            regs = re.search(r"\{([^}]*)\}", args)
            if regs:
                n = count_regs(regs.group(1))
                funcs[cur][0] += (8 if "d" in regs.group(1) else 4) * n
        elif base in ("sub", "subw") and re.match(r"sp,\s*(sp,\s*)?#", args):
            funcs[cur][0] += int(re.search(r"#(\d+)", args).group(1))
        elif base in ("bl", "blx", "b"):
            t = re.search(r"<([^>+]+)>", args)
            if t and t.group(1) != cur:
                funcs[cur][1].add(t.group(1))
            elif base == "blx" and not t:
                funcs[cur][2] = True
    return {k: (v[0], v[1], v[2]) for k, v in funcs.items()}


def count_regs(text):
    n = 0
    for part in text.split(","):
        part = part.strip()
        m = re.match(r"([a-z]+)(\d+)-[a-z]+(\d+)", part)
        n += (int(m.group(3)) - int(m.group(2)) + 1) if m else 1
    return n


def elf_symbols(elf, nm):
    out = subprocess.run([nm, elf], check=True, stdout=subprocess.PIPE, text=True).stdout
    funcs, absval = set(), {}
    for line in out.splitlines():
        p = line.split()
        if len(p) == 3:
            if p[1] in "tTwW":
                funcs.add(p[2])
            if p[1] in "aA":
                absval[p[2]] = int(p[0], 16)
    return funcs, absval


def main():
    ap = argparse.ArgumentParser(description="worst-case stack from .su/.ci files")
    ap.add_argument("build_dir")
    ap.add_argument("--elf", help="image to analyse (default: the one .elf under build_dir)")
    ap.add_argument("--limit", type=int, help="stack bytes available (default: _stack_size)")
    ap.add_argument("--top", type=int, default=12, help="largest frames to list")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    a = ap.parse_args()

    elf = a.elf
    if not elf:
        elves = [os.path.join(r, f) for r, _, fs in os.walk(a.build_dir) for f in fs
                 if f.endswith(".elf")]
        if len(elves) != 1:
            sys.exit(f"stack_report: found {len(elves)} .elf files under {a.build_dir}; pass --elf")
        elf = elves[0]

    g = Graph()
    lto = lto_callgraphs(elf)
    read_callgraphs(a.build_dir, g, lto)
    linked, absval = elf_symbols(elf, a.nm)
    disasm = read_disassembly(elf, a.objdump)

    # Our functions that made it into the image, by title; a static's title carries its file.
    ours = {t for t in g.defined if short(t) in linked}
    by_name = {}
    for t in ours:
        by_name.setdefault(short(t), []).append(t)

    def resolve(title):
        """Callee title -> the titles whose frames count for it."""
        if title in ours:
            return [title]
        if title in by_name:
            return by_name[title]
        if title == INDIRECT:
            return [INDIRECT]
        return ["lib:" + title] if title in disasm else []

    # Library functions: from the disassembly, recursively.
    def lib_calls(name):
        return ["lib:" + c if c not in by_name else by_name[c][0] for c in disasm[name][1]]

    roots = ["Reset_Handler"] + sorted(
        n for n in linked
        if (n.endswith("_Handler") or n.endswith("_IRQHandler")) and n != "Reset_Handler"
        and n != "Default_Handler" and n in by_name)
    called = set()
    for src, dsts in g.calls.items():
        if src in ours:
            for d in dsts:
                for r in resolve(d):
                    called.add(r)
    indirect_targets = sorted(t for t in ours if t not in called and short(t) not in roots
                              and short(t) != "main")

    def callees_of(node):
        if node.startswith("lib:"):
            return lib_calls(node[4:])
        return [r for d in sorted(g.calls.get(node, ())) for r in resolve(d)]

    # Which candidates make no indirect call themselves, however deep (the HAL callbacks).
    reaches = {}

    def reaches_indirect(node, seen):
        if node in reaches:
            return reaches[node]
        if node in seen:
            return False
        seen.add(node)
        r = any(c == INDIRECT or reaches_indirect(c, seen) for c in callees_of(node))
        reaches[node] = r
        return r

    leaf_targets = [t for t in indirect_targets if not reaches_indirect(t, set())]

    memo, on_path, recursion = {}, [], []

    def worst(node, nested):
        """(bytes, path, exact) of the deepest stack from node. Two levels of dispatch: an
        indirect call reaches any candidate, an indirect call made below one of those
        reaches only candidates that make no indirect call (the HAL callbacks). A cycle that
        closes through an indirect call is cut (no recursion through function pointers);
        results that depended on such a cut are not memoised (exact = False)."""
        key = (node, nested)
        if key in memo:
            return memo[key]
        if node in on_path and node != INDIRECT:
            if INDIRECT in on_path[on_path.index(node):]:
                return (0, [short(node) + " (cycle through a pointer: cut)"], False)
            recursion.append(node)
            return (float("inf"), [short(node) + " (recursion)"], True)
        on_path.append(node)
        if node == INDIRECT:
            own, callees = 0, (leaf_targets if nested else indirect_targets)
            nested = True
        else:
            own = g.frame.get(node, 0) if not node.startswith("lib:") else disasm[node[4:]][0]
            callees = callees_of(node)
        best, exact = (0, []), True
        for c in callees:
            w = worst(c, nested)
            exact = exact and w[2]
            if w[0] > best[0]:
                best = w
        on_path.pop()
        label = node if node.startswith("lib:") else short(node)
        res = (own + best[0], [f"{label} {own}"] + best[1], exact)
        if exact:
            memo[key] = res
        return res

    print(f"stack report for {elf}")
    if lto:
        print(f"  LTO image: frames and calls from the link-time code generation ({len(lto)} ltrans .ci files)")
    print(f"  {len(ours)} of our functions linked (frames from .su/.ci); library functions "
          f"from the disassembly; indirect calls -> {len(indirect_targets)} candidate targets "
          f"({len(leaf_targets)} of them make no indirect call)")
    dyn = [t for t in ours if g.kind.get(t, "static") != "static"]
    for t in sorted(dyn):
        print(f"  note: {short(t)} has a {g.kind[t]} frame ({g.where.get(t, '')})")

    results = {}
    for r in roots:
        titles = by_name.get(r, [])
        if not titles:
            continue
        results[r] = worst(titles[0], False)[:2]

    main_bytes, main_path = results.get("Reset_Handler", (0, []))
    print(f"\nmain thread (Reset_Handler): worst path {main_bytes} bytes")
    for step in main_path:
        print(f"    {step}")
    handler_sum = 0
    for r in roots[1:]:
        if r in results:
            b, p = results[r]
            handler_sum += b + EXC_FRAME_BYTES
            print(f"handler {r}: {b} bytes + {EXC_FRAME_BYTES} exception frame  "
                  f"[{' > '.join(p)}]")
    bound = main_bytes + handler_sum
    print(f"\nupper bound, every handler nested on the deepest main-thread point: {bound} bytes")
    if recursion:
        print(f"RECURSION through {sorted(set(recursion))}: no finite bound")

    frames = sorted(((g.frame[t], t) for t in ours), reverse=True)[: a.top]
    print(f"\nlargest frames of our code:")
    for b, t in frames:
        print(f"  {b:6d}  {short(t):32s} {g.where.get(t, '')}")

    limit = a.limit if a.limit is not None else absval.get("_stack_size")
    if limit:
        print(f"\nstack reserved: {limit} bytes, margin {limit - bound} bytes "
              f"({100.0 * bound / limit:.0f} % used at worst)")
        if bound > limit:
            print("FAIL: the worst case does not fit the reserved stack")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
