#!/usr/bin/env python3
"""The match loops of a GCC assembly file, as llvm-mca regions (for scripts/mca.sh).

Usage: mca_loops.py ASSEMBLY.s FUNCTION_REGEX FILE:LINE [FILE:LINE ...] > REGIONS.s

In each function whose demangled name matches FUNCTION_REGEX, the control-flow graph is built
from the text (blocks end at labels, jumps and returns) and, for every back edge (a jump to a
block that dominates it), its natural loop: the head and every block that reaches the jump
without passing through the head. A loop is a match loop when it holds code of a FILE:LINE
given (the `for` tagged `mca: match loop`; the line tables come from -g1). Of those,
the innermost ones (holding no other) are written, each as one region in text order: the
instructions one iteration can run. A loop with branches inside
gets every side of them, so its prediction is an upper bound on one iteration.
"""
import re
import subprocess
import sys


def demangle(names):
    out = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True, text=True, check=True).stdout
    return out.splitlines()


def functions(lines):
    """(mangled name, first line index, last line index) of each function."""
    starts = {}
    for i, line in enumerate(lines):
        m = re.match(r"\s*\.type\s+([^,]+),\s*@function", line)
        if m:
            starts[m.group(1)] = None
    result = []
    current = None
    for i, line in enumerate(lines):
        if line.endswith(":") and line[:-1] in starts:
            current = (line[:-1], i)
        m = re.match(r"\s*\.size\s+([^,]+),", line)
        if m and current and m.group(1) == current[0]:
            result.append((current[0], current[1], i))
            current = None
    return result


def blocks_of(lines, first, last, files):
    """Blocks of one function: lists of (text, where) with where = 'file:line' of the instruction."""
    blocks, labels, block, where = [], {}, [], None
    for line in lines[first + 1:last]:
        s = line.strip()
        if s.startswith(".loc"):
            parts = s.split()
            where = f"{files.get(parts[1], parts[1])}:{parts[2]}"
            continue
        if s.startswith(".file"):
            parts = s.split()
            if len(parts) >= 3:
                files[parts[1]] = parts[-1].strip('"').split("/")[-1]
            continue
        if re.match(r"^\.L\w+:$", s):
            if block:
                blocks.append(block)
            block = []
            labels[s[:-1]] = len(blocks)
            continue
        if not s or s.startswith(".") or s.startswith("#"):
            continue
        block.append((s, where))
        op = s.split()[0]
        if op.startswith("j") or op.startswith("ret"):
            blocks.append(block)
            block = []
    if block:
        blocks.append(block)
    return blocks, labels


def successors(blocks, labels):
    succ = []
    for b, block in enumerate(blocks):
        out = set()
        if block:
            parts = block[-1][0].split()
            op = parts[0]
            if op.startswith("j") and len(parts) > 1 and parts[1] in labels:
                out.add(labels[parts[1]])
            if not (op == "jmp" or op.startswith("ret")) and b + 1 < len(blocks):
                out.add(b + 1)
        elif b + 1 < len(blocks):
            out.add(b + 1)
        succ.append(out)
    return succ


def dominators(succ):
    """dom[b]: the blocks on every path from the entry (block 0) to b (the iterative algorithm)."""
    n = len(succ)
    pred = [set() for _ in range(n)]
    for b, out in enumerate(succ):
        for s in out:
            pred[s].add(b)
    everything = set(range(n))
    dom = [everything for _ in range(n)]
    dom[0] = {0}
    changed = True
    while changed:
        changed = False
        for b in range(1, n):
            new = set.intersection(*(dom[p] for p in pred[b])) if pred[b] else set()
            new = new | {b}
            if new != dom[b]:
                dom[b], changed = new, True
    return dom, pred


def natural_loops(blocks, succ):
    """(head, latch, body) for each back edge latch -> head (head dominates latch)."""
    dom, pred = dominators(succ)
    loops = []
    for b, out in enumerate(succ):
        for head in out:
            if head in dom[b]:
                body, work = {head, b}, [b]
                while work:
                    n = work.pop()
                    for p in pred[n]:
                        if p not in body:
                            body.add(p)
                            work.append(p)
                loops.append((head, b, body))
    return loops


def main():
    path, pattern, tagged = sys.argv[1], re.compile(sys.argv[2]), set(sys.argv[3:])
    lines = open(path).read().splitlines()
    files = {}
    for line in lines:  # the line tables' file numbers, wherever they are declared
        parts = line.split()
        if len(parts) >= 3 and parts[0] == ".file":
            files[parts[1]] = parts[-1].strip('"').split("/")[-1]
    found = 0
    funcs = functions(lines)
    for (name, first, last), plain in zip(funcs, demangle([f[0] for f in funcs])):
        if not pattern.search(plain):
            continue
        blocks, labels = blocks_of(lines, first, last, files)
        succ = successors(blocks, labels)
        # The loop of a tagged `for` holds that line's code (its increment and compare). Loops of
        # one head are one loop.
        bodies = {}
        for head, latch, body in natural_loops(blocks, succ):
            bodies.setdefault(head, set()).update(body)
        bodies = {h: l for h, l in bodies.items() if any(w in tagged for b in l for _, w in blocks[b])}
        loops = list(bodies.values())
        innermost = [l for l in loops if not any(o < l for o in loops)]
        for loop in innermost:
            tag = sorted({w for b in loop for _, w in blocks[b] if w in tagged})[0]
            print("# LLVM-MCA-BEGIN " + tag)
            for b in sorted(loop):
                for text, _ in blocks[b]:
                    print("\t" + text)
            print("# LLVM-MCA-END")
            found += 1
    sys.exit(0 if found else 1)


if __name__ == "__main__":
    main()
