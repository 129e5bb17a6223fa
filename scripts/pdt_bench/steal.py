"""CPU time the hypervisor took from this machine during a measurement.

On a virtual machine, /proc/stat's `steal` column counts the time a virtual CPU was ready to
run but the host ran something else. Timings taken while it is high are slower for reasons
outside pdt, and only comparable with runs taken side by side; the benchmarks print it so a
reader can tell.
"""

from dataclasses import dataclass
from pathlib import Path

# Above this share of the CPUs' time, a benchmark says its timings are unreliable.
UNRELIABLE_STEAL = 0.05


@dataclass(frozen=True)
class CpuTimes:
    steal: int  # clock ticks, all CPUs
    total: int


def parse_proc_stat(text):
    """The aggregate `cpu` line of /proc/stat (user nice system idle iowait irq softirq steal
    ...; guest time is already inside user and nice, so it is not added again)."""
    for line in text.splitlines():
        fields = line.split()
        if fields and fields[0] == "cpu":
            ticks = [int(v) for v in fields[1:9]]
            ticks += [0] * (8 - len(ticks))  # kernels before 2.6.11 have no steal column
            return CpuTimes(steal=ticks[7], total=sum(ticks))
    raise ValueError("no aggregate 'cpu' line in /proc/stat")


def cpu_times(path="/proc/stat"):
    return parse_proc_stat(Path(path).read_text())


def steal_fraction(before, after):
    """Share of the CPUs' time stolen between two readings (0 when no time passed)."""
    total = after.total - before.total
    return (after.steal - before.steal) / total if total > 0 else 0.0


def steal_note(fraction):
    """A line for the report: the stolen share, and a warning when it is large."""
    note = f"CPU time stolen by the hypervisor during the run: {100 * fraction:.1f} %"
    if fraction > UNRELIABLE_STEAL:
        note += (f" (over {100 * UNRELIABLE_STEAL:.0f} %: these timings are slower than the "
                 "machine is; compare only with runs taken beside them)")
    return note
