"""Where the optimiser's time goes: Linux ``perf`` samples of the reference solve, by compiled kernel function.

``perf`` sees Numba's compiled code as anonymous memory. So the script runs a child that compiles the project's
kernels afresh in an empty Numba cache (so that LLVM can say where it loaded each function), solves the reference
problem once, then records itself with ``perf record`` (the software clock: it works in virtual machines without
hardware counters) while it solves it again; the samples are counted per compiled function. A function inlined
into its caller counts as the caller (``_one_cell_pair`` in ``relax``); NumPy, pandas and the interpreter are
"outside the kernels".

Usage: ``python benchmarks/profile_dp.py [--solves N] [--json]``; needs ``perf`` (Debian: linux-perf) and
``kernel.perf_event_paranoid`` at most 2, as it is by default.
"""

from __future__ import annotations

import argparse
import bisect
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _child(solves: int, data: str, symbols_path: str) -> None:
    """Solve the reference problem once (compiling), then ``solves`` times on one core under ``perf record``; write
    the compiled functions' addresses."""
    sys.path.insert(0, str(ROOT))
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from bench_dp import reference_problem
    from numba.core.registry import CPUDispatcher

    from hevcore.dp import solve

    speed, car, settings = reference_problem()
    solve(speed, car, settings)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    recorder = subprocess.Popen(["perf", "record", "-q", "-e", "cpu-clock", "-F", "5000", "-o", data, "-p",
                                 str(os.getpid())])
    time.sleep(0.5)  # perf attaches
    for _ in range(solves):
        solve(speed, car, settings)
    recorder.send_signal(signal.SIGINT)
    recorder.wait()
    functions = []
    dispatchers = {id(value): value for name, module in list(sys.modules.items()) if name.startswith("hevcore")
                   for value in vars(module).values() if isinstance(value, CPUDispatcher)}
    for dispatcher in dispatchers.values():
        for compiled in dispatcher.overloads.values():
            library = compiled.library
            for function in library._final_module.functions:
                if not function.is_declaration:
                    address = library.get_pointer_to_function(function.name)
                    if address:
                        functions.append((address, function.name))
    Path(symbols_path).write_text(json.dumps(sorted(set(functions))))


def _short_name(symbol: str) -> str:
    """``hevcore.dp.kernels.relax`` from Numba's mangled ``_ZN7hevcore2dp7kernels5relaxB3v...``."""
    parts, rest = [], symbol[3:] if symbol.startswith("_ZN") else symbol
    while (match := re.match(r"(\d+)", rest)) is not None:
        size = int(match.group(1))
        start = len(match.group(1))
        parts.append(rest[start:start + size])
        rest = rest[start + size:]
        if rest.startswith("B"):
            break
    return ".".join(parts) or symbol


def profile(solves: int) -> dict[str, object]:
    """Shares of the samples in each compiled function (and outside them: NumPy, the interpreter, the kernel)."""
    if shutil.which("perf") is None:
        raise SystemExit("profile_dp needs Linux perf (Debian: apt-get install linux-perf)")
    with tempfile.TemporaryDirectory() as scratch:
        symbols, data = os.path.join(scratch, "symbols.json"), os.path.join(scratch, "perf.data")
        env = dict(os.environ, NUMBA_CACHE_DIR=os.path.join(scratch, "numba"))
        subprocess.run([sys.executable, __file__, "--child", str(solves), data, symbols], check=True, env=env,
                       cwd=ROOT)
        ips = subprocess.run(["perf", "script", "-i", data, "-F", "ip"], check=True, capture_output=True,
                             text=True).stdout.split()
        functions = [tuple(entry) for entry in json.loads(Path(symbols).read_text())]
    starts = [address for address, _ in functions]
    counts: Counter[str] = Counter()
    for ip in ips:
        address = int(ip, 16)
        at = bisect.bisect_right(starts, address) - 1
        # Samples past a function's start by more than any kernel is long are in other code.
        inside = at >= 0 and address - starts[at] < 1 << 16
        counts[_short_name(functions[at][1]) if inside else "(outside the kernels)"] += 1
    total = sum(counts.values())
    return {"samples": total, "solves": solves,
            "share": {name: count / total for name, count in counts.most_common()}}


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args[:1] == ["--child"]:
        _child(int(args[1]), args[2], args[3])
        return 0
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solves", type=int, default=40, help="timed solves to sample (default 40)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    options = parser.parse_args(args)
    result = profile(options.solves)
    if options.json:
        print(json.dumps(result))
    else:
        print(f"{result['samples']} samples over {result['solves']} reference solves on one core:")
        for name, share in result["share"].items():
            print(f"{100 * share:6.1f} %  {name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
