"""The machine a benchmark runs on, for its record.

The figures move with the processor, not only with the code: on the project's machines an Intel core and an AMD
EPYC core once differed twofold in the optimiser's backward pass (masked stores, cheap on one and microcoded on the
other). So every record names the processor, the target LLVM compiles the kernels for and the cores the process may
use.
"""

from __future__ import annotations

import os
import platform


def machine() -> dict[str, object]:
    """``cpu`` (the processor's model name), ``llvm_cpu`` (LLVM's name for the host, which the kernels are compiled
    for) and ``cores`` (those this process may run on)."""
    import llvmlite.binding as llvm

    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            model = next((line.split(":", 1)[1].strip() for line in info if line.startswith("model name")), model)
    except OSError:
        pass
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return {"cpu": model, "llvm_cpu": llvm.get_host_cpu_name(), "cores": cores}
