#!/usr/bin/env python3
"""Instructions per function inside the firmware's timed control cycles (docs/embedded.md).

Reads QEMU's translation-block log of a firmware run,
  qemu-system-arm -machine mps2-an386 ... -icount shift=0 -d in_asm,exec,nochain -D run.log \
      -kernel pendulum_firmware_adaptive_O2.elf
(stop it after some cycles: the log grows by ~40 MB per second), and sums each block's
instruction count (from in_asm) times its executions (exec) per symbol, between the two
board::ticks() calls that bracket every controller step. Pipe the output through c++filt.
"""
import collections
import re
import sys

TICKS = "_ZN5board5ticksEv"
TRACE = re.compile(r"^Trace \d+: (0x[0-9a-f]+) \[")


def main(path):
    size = {}  # host address of a translated block -> its guest instructions
    counting, pending = False, 0
    ticks_calls, previous = 0, None
    per_symbol = collections.Counter()
    for line in open(path, errors="replace"):
        if line.startswith("IN:"):
            counting, pending = True, 0
            continue
        if counting and line.startswith("0x"):
            pending += 1
            continue
        match = TRACE.match(line)
        if not match:
            continue
        block = match.group(1)
        if counting:
            size[block], counting = pending, False
        symbol = line.split("]", 1)[1].strip()
        # A timer read may be split into two blocks (I/O recompilation): count calls, not blocks.
        if symbol == TICKS:
            if previous != TICKS:
                ticks_calls += 1
            previous = symbol
            continue
        previous = symbol
        # Calls 1 and 2 time the calibration loop; then odd calls start a step, even ones end it.
        if ticks_calls > 2 and ticks_calls % 2 == 1:
            per_symbol[symbol] += size.get(block, 0)
    cycles = max((ticks_calls - 2) // 2, 1)
    total = sum(per_symbol.values())
    print(f"cycles {cycles}, instructions per cycle {total / cycles:.0f}")
    for symbol, n in per_symbol.most_common(30):
        print(f"{100 * n / total:5.1f} %  {n / cycles:9.0f}  {symbol}")


if __name__ == "__main__":
    main(sys.argv[1])
