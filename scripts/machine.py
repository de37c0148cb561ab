"""The machine a benchmark ran on, by its specification (the processor's model name from
/proc/cpuinfo, and the number of cores): what the reports print instead of a host name."""
import os
import platform


def describe() -> str:
    model = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{model or platform.processor() or platform.machine()}, {os.cpu_count()} cores"
