"""Benchmark rtglint against a plain C reader and ``wc -l``, side by side, in one run.

    python bench/run.py [--sizes 1000 100000 1000000] [--rounds 3] [--out bench/out]
                        [--linear 1 15 160] [--skip-batch] [--skip-startup] [--skip-write]
                        [--skip-export] [--skip-archive] [--archive-copies 200]

For each generated input (bench/generate.py) it runs, round-robin for ``--rounds`` rounds:
``rtglint check --format json`` (full rule set, output to /dev/null), the C reader
(bench/creader.c compiled with ``gcc -O2`` when gcc is present) and ``wc -l`` (the I/O
floor), and prints medians and min–max of wall time and peak RSS (from ``os.wait4`` of each
child), the ratios rtglint/C and rtglint/wc, MB/s and peak RSS ÷ file size. Then the
linear cost (MB/s on Maya files of about 1, 15 and 160 MB, as run and beyond the
start-up), start-up (``rtglint check --format concise`` on a 5 KB file against
``python -c "import lark"``), the writer (the lint, the write of the loaded Asset alone and
the whole ``rtglint write``, side by side), the export (the lint and ``rtglint export -o
OUT.glb``, side by side), where rtglint has them, batches (``--jobs``) and the cache, and an
archive of real-size exports (copies of the corpus files: ``--jobs 1`` and ``2`` against the
C reader run once per file, and the cost of one file in a batch by size class, each in wall
and in CPU time: on shared cores the CPU time is the figure other processes' load inflates
least). The file and start-up runs pass ``--no-cache`` (where the build has it), so that
every round lints.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import generate  # noqa: E402

CORPUS_MAN = ROOT.parent / "shared" / "corpus" / "maya" / "man.rtg"


@dataclass(frozen=True)
class Sample:
    wall: float
    rss_kb: int
    code: int
    cpu: float = 0.0  # user + system seconds of the child and every child it waited for


TIME = shutil.which("time") if Path("/usr/bin/time").exists() else None


# with PYTHONDONTWRITEBYTECODE set, an editable install would compile every module it
# changed again on every run
WITH_BYTECODE = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def run_once(
    argv: Sequence[str], stdout: int | None = subprocess.DEVNULL, env: dict[str, str] | None = None
) -> Sample:
    """Wall time, peak RSS and CPU time of one run. The RSS comes from GNU time when present:
    a child's ``ru_maxrss`` from ``wait4`` starts at the parent's RSS at fork on Linux. The
    CPU time (``wait4``'s user + system time, which counts the children the child waited
    for) is what a busy machine inflates least: on shared cores the wall time of a run grows
    with the other processes' load, its CPU time hardly. Python writes bytecode, as an
    installed package does (:data:`WITH_BYTECODE`)."""
    command = list(argv)
    env = WITH_BYTECODE if env is None else env
    if TIME:
        command = ["/usr/bin/time", "-f", "%M", "-o", "/dev/stderr", *command]
    start = time.perf_counter()
    process = subprocess.Popen(command, stdout=stdout, stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    assert process.stderr is not None
    err = process.stderr.read().decode(errors="replace").split()
    rss = int(err[-1]) if TIME and err and err[-1].isdigit() else int(usage.ru_maxrss)
    return Sample(wall, rss, code, usage.ru_utime + usage.ru_stime)


def rtglint_argv(*args: str) -> list[str]:
    return [sys.executable, "-m", "rtglint", *args]


def median_range(values: Sequence[float]) -> tuple[float, float, float]:
    return statistics.median(values), min(values), max(values)


def compile_reader(out: Path) -> Path | None:
    gcc = shutil.which("gcc")
    if gcc is None:
        return None
    binary = out / "creader"
    subprocess.run([gcc, "-O2", "-o", str(binary), str(HERE / "creader.c")], check=True)
    return binary


def _no_cache() -> list[str]:
    """``--no-cache`` where the build has a result cache: the file and start-up figures
    measure linting, not a cache hit of the previous round."""
    return ["--no-cache"] if _has_option("--no-cache") else []


def bench_files(files: Sequence[Path], reader: Path | None, rounds: int) -> list[str]:
    no_cache = _no_cache()
    commands = {
        "rtglint": lambda f: rtglint_argv("check", "--format", "json", *no_cache, str(f)),
        "C": (lambda f: [str(reader), str(f)]) if reader else None,
        "wc -l": lambda f: ["wc", "-l", str(f)],
    }
    rows = ["| input | MB | rtglint s (min–max) | C s | wc -l s | rtglint/C | rtglint/wc | MB/s | RSS MB | RSS/size |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for path in files:
        size_mb = path.stat().st_size / 1e6
        samples: dict[str, list[Sample]] = {name: [] for name, c in commands.items() if c}
        for _ in range(rounds):
            for name, command in commands.items():
                if command is not None:
                    samples[name].append(run_once(command(path)))
        lint = median_range([s.wall for s in samples["rtglint"]])
        rss = statistics.median([s.rss_kb for s in samples["rtglint"]]) / 1024
        c_wall = statistics.median([s.wall for s in samples["C"]]) if "C" in samples else float("nan")
        wc_wall = statistics.median([s.wall for s in samples["wc -l"]])
        rows.append(
            f"| {path.name} | {size_mb:.1f} | {lint[0]:.3f} ({lint[1]:.3f}–{lint[2]:.3f}) | {c_wall:.3f} | "
            f"{wc_wall:.3f} | {lint[0] / c_wall:.2f} | {lint[0] / max(wc_wall, 1e-6):.1f} | "
            f"{size_mb / lint[0]:.1f} | {rss:.0f} | {rss / max(size_mb, 1e-6) * 1.048576:.2f} |"
        )
        print(rows[-1], flush=True)
    return rows


# The write of a loaded Asset alone: load, give the freed heap back, fork; the child writes
# and its ru_maxrss (which starts at the parent's RSS at the fork, on Linux) is the peak of
# the write with the Asset in memory. Prints: seconds, peak KB.
WRITE_ONLY = """
import ctypes, os, sys, time
import rtglint
asset = rtglint.load(sys.argv[1])
try:
    ctypes.CDLL("libc.so.6").malloc_trim(0)
except OSError:
    pass
pid = os.fork()
if pid == 0:
    start = time.perf_counter()
    rtglint.write(asset, sys.argv[2])
    os.write(1, f"{time.perf_counter() - start:.6f}".encode())
    os._exit(0)
_, status, usage = os.wait4(pid, 0)
assert os.waitstatus_to_exitcode(status) == 0
print("", usage.ru_maxrss)
"""


def bench_write(files: Sequence[Path], rounds: int, out: Path) -> list[str]:
    """Per input, alternately for ``rounds`` rounds: ``rtglint check --format json`` (the
    lint), the write of the loaded Asset alone (:data:`WRITE_ONLY`) and the whole
    ``rtglint write FILE -o OUT`` (load and write); medians, the write's time over the
    lint's, peak RSS over the file size, and whether the file written is the input byte
    for byte."""
    no_cache = _no_cache()
    target = out / "written"
    target.mkdir(parents=True, exist_ok=True)
    rows = ["| input | MB | lint s | write s (Asset loaded) | write ÷ lint | write RSS MB | ÷ size | "
            "`rtglint write` s | RSS MB | ÷ size | identical |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for path in files:
        size_mb = path.stat().st_size / 1e6
        lints, alone, alone_rss, whole = [], [], [], []
        written = target / path.name
        for _ in range(rounds):
            lints.append(run_once(rtglint_argv("check", "--format", "json", *no_cache, str(path))))
            done = subprocess.run([sys.executable, "-c", WRITE_ONLY, str(path), str(written)], capture_output=True,
                                  text=True, check=True, env=WITH_BYTECODE)
            seconds, peak = done.stdout.split()
            alone.append(float(seconds))
            alone_rss.append(int(peak) / 1024)
            whole.append(run_once(rtglint_argv("write", str(path), "-o", str(written))))
        lint = statistics.median(s.wall for s in lints)
        write = statistics.median(alone)
        rss = statistics.median(alone_rss)
        command = statistics.median(s.wall for s in whole)
        command_rss = statistics.median(s.rss_kb for s in whole) / 1024
        same = "yes" if written.read_bytes() == path.read_bytes() else "no"
        mb = max(size_mb, 1e-6) / 1.048576
        rows.append(f"| {path.name} | {size_mb:.1f} | {lint:.3f} | {write:.3f} | {write / lint:.2f} | {rss:.0f} | "
                    f"{rss / mb:.2f} | {command:.3f} | {command_rss:.0f} | {command_rss / mb:.2f} | {same} |")
        print(rows[-1], flush=True)
    return rows


def bench_export(files: Sequence[Path], rounds: int, out: Path) -> list[str]:
    """Per input with geometry, alternately for ``rounds`` rounds: ``rtglint check --format
    json`` (the lint) and ``rtglint export FILE -o OUT.glb`` (load, refuse-or-export, the
    whole glTF written); medians, export ÷ lint (the target: at most 2 on the 1M-polygon
    Maya file) and peak RSS."""
    import importlib.util

    rows = ["| input | MB | lint s (min–max) | export .glb s (min–max) | export ÷ lint | lint RSS MB | "
            "export RSS MB | glb MB |", "|---|---|---|---|---|---|---|---|"]
    if any(importlib.util.find_spec(name) is None for name in ("PIL", "pygltflib")):
        return rows + ["| the export extra is not installed (pip install '.[export]') | | | | | | | |"]
    no_cache = _no_cache()
    target = out / "exported"
    target.mkdir(parents=True, exist_ok=True)
    for path in files:
        if path.suffix != ".rtg":  # an AnimRTG stream has no geometry
            continue
        size_mb = path.stat().st_size / 1e6
        glb = target / f"{path.stem}.glb"
        lints, exports = [], []
        for _ in range(rounds):
            lints.append(run_once(rtglint_argv("check", "--format", "json", *no_cache, str(path))))
            exports.append(run_once(rtglint_argv("export", str(path), "-o", str(glb))))
        failed = sorted({s.code for s in exports if s.code != 0})
        if failed:  # a time of a failed export would mean nothing
            rows.append(f"| {path.name} | {size_mb:.1f} | export failed (exit {failed}) | | | | | |")
            print(rows[-1], flush=True)
            continue
        lint = median_range([s.wall for s in lints])
        made = median_range([s.wall for s in exports])
        rows.append(f"| {path.name} | {size_mb:.1f} | {lint[0]:.3f} ({lint[1]:.3f}–{lint[2]:.3f}) | "
                    f"{made[0]:.3f} ({made[1]:.3f}–{made[2]:.3f}) | {made[0] / lint[0]:.2f} | "
                    f"{statistics.median(s.rss_kb for s in lints) / 1024:.0f} | "
                    f"{statistics.median(s.rss_kb for s in exports) / 1024:.0f} | {glb.stat().st_size / 1e6:.1f} |")
        print(rows[-1], flush=True)
    return rows


def bench_startup(rounds: int, out: Path) -> list[str]:
    """``rtglint check --format concise`` on a 5 KB file against ``python -c "import lark"``,
    alternately (so that a busy moment of the machine hits both), ``3 × rounds`` runs each
    (at least 7) after one warm-up run of each (it writes the bytecode), with the floors the
    dependencies set (``import typer, lark`` and ``import numpy, typer, lark``) beside them.
    The target is measured on runs that lint (``--no-cache``); where the build has a cache,
    the same command with a warm cache (the file unchanged since the warm-up) is shown too,
    as a second ratio."""
    target = CORPUS_MAN if CORPUS_MAN.exists() else ROOT / "examples" / "rtg20" / "plane_maya.rtg"
    no_cache = _no_cache()
    commands = {
        "lark": [sys.executable, "-c", "import lark"],
        "rtglint": rtglint_argv("check", "--format", "concise", *no_cache, str(target)),
    }
    # the floors the dependencies set, before any of rtglint runs (imports only)
    floors = {"typer, lark": "import typer, lark", "numpy, typer, lark": "import numpy, typer, lark"}
    commands |= {name: [sys.executable, "-c", code] for name, code in floors.items()}
    if no_cache:
        cache_dir = out / "startup_cache"
        shutil.rmtree(cache_dir, ignore_errors=True)
        commands["cached"] = rtglint_argv("check", "--format", "concise", "--cache-dir", str(cache_dir),
                                          str(target))
    for command in commands.values():  # warm-up: bytecode, the parser cache
        subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=WITH_BYTECODE)
    walls: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(max(7, rounds * 3)):
        for name, command in commands.items():
            walls[name].append(run_once(command).wall)
    lark, lint = walls["lark"], walls["rtglint"]
    ratio = statistics.median(lint) / statistics.median(lark)
    rows = [
        "| start-up | median s (min–max) |",
        "|---|---|",
        f"| python -c 'import lark' | {statistics.median(lark):.3f} ({min(lark):.3f}–{max(lark):.3f}) |",
        f"| rtglint check --format concise {' '.join(no_cache + [target.name])} | "
        f"{statistics.median(lint):.3f} ({min(lint):.3f}–{max(lint):.3f}) |",
        f"| ratio (target ≤ 1.5) | {ratio:.2f} |",
    ]
    rows += [f"| floor: python -c 'import {name}' | {statistics.median(walls[name]):.3f} "
             f"(ratio {statistics.median(walls[name]) / statistics.median(lark):.2f}) |" for name in floors]
    if "cached" in walls:
        cached = walls["cached"]
        rows += [f"| the same with a warm cache (no `--no-cache`) | {statistics.median(cached):.3f} "
                 f"({min(cached):.3f}–{max(cached):.3f}) |",
                 f"| ratio, warm cache | {statistics.median(cached) / statistics.median(lark):.2f} |"]
    return rows


LINEAR_MB = (1, 15, 160)  # the sizes the linear-cost target names
_MAYA_MB_PER_POLYGON = 266.56 / 1e6  # generate.maya: one object, n-gons, CRLF


def bench_linear(out: Path, rounds: int, sizes_mb: Sequence[float] = LINEAR_MB) -> list[str]:
    """MB/s of ``rtglint check --format json`` on one-object Maya files of about 1, 15 and
    160 MB, round-robin with the same command on a 5 KB file (the start-up), ``3 × rounds``
    rounds (at least 9): MB/s as run, and MB/s of the time beyond the start-up (what each
    further megabyte costs: the median over the rounds of each file's time less the
    start-up's in the same round)."""
    files = []
    for size in sizes_mb:
        polygons = max(100, round(size / _MAYA_MB_PER_POLYGON))
        listing = subprocess.run([sys.executable, str(HERE / "generate.py"), str(out / "inputs"),
                                  "--polygons", str(polygons), "--only", f"maya_{polygons}.rtg"],
                                 capture_output=True, text=True, check=True)
        files += [Path(line.split("\t")[0]) for line in listing.stdout.splitlines()]
    small = CORPUS_MAN if CORPUS_MAN.exists() else ROOT / "examples" / "rtg20" / "plane_maya.rtg"
    no_cache = _no_cache()
    walls: dict[Path, list[float]] = {path: [] for path in [small, *files]}
    for _ in range(max(9, rounds * 3)):  # the 1 MB file's time beyond the start-up is a few ms
        for path in walls:
            walls[path].append(run_once(rtglint_argv("check", "--format", "json", *no_cache, str(path))).wall)
    start_up = statistics.median(walls[small])
    rows = ["| input | MB | rtglint s (min–max) | MB/s | MB/s beyond the start-up |", "|---|---|---|---|---|"]
    gross, net = [], []
    for path in files:
        size_mb = path.stat().st_size / 1e6
        wall = median_range(walls[path])
        gross.append(size_mb / wall[0])
        # each round's time less the start-up run just before it: the machine's drift
        # from one round to the next cancels out
        beyond = statistics.median(a - b for a, b in zip(walls[path], walls[small], strict=True))
        net.append(size_mb / max(beyond, 1e-6))
        rows.append(f"| {path.name} | {size_mb:.1f} | {wall[0]:.3f} ({wall[1]:.3f}–{wall[2]:.3f}) | "
                    f"{gross[-1]:.1f} | {net[-1]:.1f} |")
        print(rows[-1], flush=True)
    rows.append(f"| start-up ({small.name}) | — | {start_up:.3f} | — | — |")
    rows.append(f"| spread, highest ÷ lowest − 1 (target within ±25%) | — | — | "
                f"{max(gross) / min(gross) - 1:+.0%} | {max(net) / min(net) - 1:+.0%} |")
    return rows


def _has_option(option: str) -> bool:
    result = subprocess.run(rtglint_argv("check", "--help"), capture_output=True, text=True, env=WITH_BYTECODE)
    return option in result.stdout


def _spin_pair(spins: int, together: bool) -> float:
    """Wall time of two processes of pure Python arithmetic, at once or one after the other."""
    argv = [sys.executable, "-c", f"s = 0\nfor i in range({spins}):\n    s += i * i\n"]
    start = time.perf_counter()
    if together:
        children = [subprocess.Popen(argv) for _ in range(2)]
        for child in children:
            child.wait()
    else:
        for _ in range(2):
            subprocess.run(argv, check=True)
    return time.perf_counter() - start


def machine_ceiling(rounds: int, spins: int = 30_000_000) -> float:
    """What two processes gain on this machine at all (the ceiling of ``--jobs 2``): the
    median of serial / together for the same CPU-bound work, rounds interleaved. Virtual
    cores shared with other guests give much less than 2."""
    serial, together = [], []
    for _ in range(rounds):
        serial.append(_spin_pair(spins, together=False))
        together.append(_spin_pair(spins, together=True))
    return statistics.median(serial) / statistics.median(together)


def bench_batch(out: Path, rounds: int, count: int) -> list[str]:
    folder = out / "batch"
    if not folder.exists() or len(list(folder.glob("*.rtg"))) != count:
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        text = generate.maya(1000)
        for i in range(count):
            (folder / f"asset_{i:05d}.rtg").write_text(text.replace("mesh0", f"mesh{i}"), newline="")
    lines = ["| batch | median s (min–max) |", "|---|---|"]
    if not _has_option("--jobs"):
        return lines + ["| --jobs | not available in this build |"]
    cache = ["--no-cache"] if _has_option("--no-cache") else []
    results: dict[str, list[float]] = {}
    for jobs in ("1", "2"):
        results[jobs] = [run_once(rtglint_argv("check", "--format", "concise", "--jobs", jobs, *cache,
                                               str(folder))).wall for _ in range(rounds)]
        m, lo, hi = median_range(results[jobs])
        lines.append(f"| {count} files, --jobs {jobs} | {m:.2f} ({lo:.2f}–{hi:.2f}) |")
    speedup = statistics.median(results["1"]) / statistics.median(results["2"])
    lines.append(f"| speed-up --jobs 2 vs 1 (target ≥ 1.7) | {speedup:.2f} |")
    lines.append(f"| the machine: 2 processes of pure Python vs 1 after the other | {machine_ceiling(rounds):.2f} |")
    if cache:
        cache_dir = out / "cache"
        firsts, seconds = [], []
        for _ in range(rounds):
            shutil.rmtree(cache_dir, ignore_errors=True)
            argv = rtglint_argv("check", "--format", "concise", "--cache-dir", str(cache_dir), str(folder))
            firsts.append(run_once(argv).wall)
            seconds.append(run_once(argv).wall)
        ratio = statistics.median(firsts) / statistics.median(seconds)
        lines.append(f"| cold cache | {statistics.median(firsts):.2f} |")
        lines.append(f"| warm cache | {statistics.median(seconds):.2f} |")
        lines.append(f"| cold/warm (target ≥ 10) | {ratio:.1f} |")
    return lines


CORPUS = ROOT.parent / "shared" / "corpus" / "maya"
ARCHIVE_COPIES = 200  # of each real export: six of them make an archive of 1,200 files


def archive(out: Path, copies: int = ARCHIVE_COPIES) -> Path | None:
    """An archive of ordinary exports: ``copies`` copies of each corpus file, one folder per
    file (None where ../shared is absent). The copies are made in ``out`` (bench/out, not
    committed): the corpus stays where it is."""
    sources = sorted(CORPUS.glob("*.rtg"))
    if not sources:
        return None
    folder = out / "archive"
    if len(list(folder.rglob("*.rtg"))) != copies * len(sources):
        shutil.rmtree(folder, ignore_errors=True)
        for source in sources:
            data = source.read_bytes()
            (folder / source.stem).mkdir(parents=True)
            for k in range(copies):
                (folder / source.stem / f"{source.stem}_{k:04d}.rtg").write_bytes(data)
    return folder


def c_loop(reader: Path, files: Sequence[Path]) -> Sample:
    """The C reader run once per file, one process after the other, as a pipeline script
    runs a reader (a shell loop): its wall and CPU time (the shell's and every reader's)."""
    script = 'for f in "$@"; do "$0" "$f" > /dev/null; done'
    sample = run_once(["sh", "-c", script, str(reader), *map(str, files)])
    assert sample.code == 0, "the C reader failed"
    return sample


def _in_batch(many: Sequence[Sample], one: Sequence[Sample], copies: int, kind: str) -> float:
    """The ms of one more file in a batch of ``copies`` (``many``: runs over them all, ``one``:
    over one of them), in ``kind`` (``wall`` or ``cpu``) time."""
    over = statistics.median(getattr(s, kind) for s in many) - statistics.median(getattr(s, kind) for s in one)
    return over / (copies - 1) * 1e3


def _alone(loops: Sequence[Sample], copies: int, kind: str) -> float:
    """The ms a file of the C reader run once per file (``loops``: the shell loops over the copies)."""
    return statistics.median(getattr(s, kind) for s in loops) / copies * 1e3


def bench_archive(out: Path, reader: Path | None, rounds: int, copies: int = ARCHIVE_COPIES) -> list[str]:
    """The real-size archive: ``rtglint check --no-cache --jobs 1`` and ``--jobs 2`` over
    1,200 copies of the six corpus exports against the C reader run once per file, rounds
    alternating; then the cost of one file inside a batch by size class: per corpus file,
    (a run over its copies − a run over one copy) / (copies − 1), beside the C reader's
    time per file in its own process. A ratio is the median of the rounds' ratios. Each
    figure is given in wall time and in CPU time
    (user + system): on a machine whose cores other processes share, the wall times grow
    with their load and the CPU times less (``--jobs 2`` has no CPU figure: it spends the
    CPU time of two processes to save wall time)."""
    folder = archive(out, copies)
    if folder is None:
        return ["| archive | ../shared/corpus/maya is absent: skipped |"]
    if reader is None:
        return ["| archive | no gcc for the C reader: skipped |"]
    files = sorted(folder.rglob("*.rtg"))
    megabytes = sum(f.stat().st_size for f in files) / 1e6
    check = ["check", "--format", "concise", *_no_cache()]
    samples: dict[str, list[Sample]] = {"jobs 1": [], "jobs 2": [], "C": []}
    for _ in range(rounds):
        samples["jobs 1"].append(run_once(rtglint_argv(*check, "--jobs", "1", str(folder))))
        samples["jobs 2"].append(run_once(rtglint_argv(*check, "--jobs", "2", str(folder))))
        samples["C"].append(c_loop(reader, files))
    rows = [f"| archive: {len(files)} files, {megabytes:.0f} MB | median s (min–max) | ÷ C loop "
            "| CPU s | CPU ÷ C loop |", "|---|---|---|---|---|"]
    for name, label in (("jobs 1", "rtglint --jobs 1 (target ≤ 1.5, stretch 1.0)"),
                        ("jobs 2", "rtglint --jobs 2"), ("C", "C reader, once per file")):
        m, lo, hi = median_range([s.wall for s in samples[name]])
        cpu = statistics.median(s.cpu for s in samples[name])
        # each ratio is the median of the rounds' own ratios: the machine's speed drifts
        # from one minute to the next, and a round's runs are next to each other
        ratio = statistics.median(s.wall / c.wall for s, c in zip(samples[name], samples["C"], strict=True))
        cpu_ratio = statistics.median(s.cpu / c.cpu for s, c in zip(samples[name], samples["C"], strict=True))
        # (the pool's workers are not the run's waited-for children: no CPU figure for --jobs 2)
        spent = "– | –" if name == "jobs 2" else f"{cpu:.2f} | {cpu_ratio:.2f}"
        rows.append(f"| {label} | {m:.2f} ({lo:.2f}–{hi:.2f}) | {ratio:.2f} | {spent} |")
    # each round's own ratio, in the order run: on shared cores the rounds of a slow minute
    # stand out, and the median above is read against them
    each = ", ".join(f"{s.wall / c.wall:.2f}" for s, c in zip(samples["jobs 1"], samples["C"], strict=True))
    rows += ["", f"Each round's `--jobs 1` ÷ C loop, in the order run: {each}."]
    rows += ["", "| one file in a batch | KB | rtglint ms a file (target for the 2 KB file ≤ 1.5) | "
             "C reader ms a file (own process) | rtglint CPU ms | C reader CPU ms |", "|---|---|---|---|---|---|"]
    for sub in sorted(p for p in folder.iterdir() if p.is_dir()):
        copied = sorted(sub.glob("*.rtg"))
        many, one, alone = [], [], []
        for _ in range(rounds):
            many.append(run_once(rtglint_argv(*check, "--jobs", "1", str(sub))))
            one.append(run_once(rtglint_argv(*check, "--jobs", "1", str(copied[0]))))
            alone.append(c_loop(reader, copied))
        n = len(copied)
        rows.append(f"| {sub.name}.rtg | {copied[0].stat().st_size / 1e3:.1f} | {_in_batch(many, one, n, 'wall'):.2f} | "
                    f"{_alone(alone, n, 'wall'):.2f} | {_in_batch(many, one, n, 'cpu'):.2f} | {_alone(alone, n, 'cpu'):.2f} |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 100000, 1000000])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--out", type=Path, default=HERE / "out")
    parser.add_argument("--batch", type=int, default=2000, help="files in the batch benchmark")
    parser.add_argument("--skip-batch", action="store_true")
    parser.add_argument("--skip-startup", action="store_true")
    parser.add_argument("--skip-write", action="store_true")
    parser.add_argument("--skip-export", action="store_true")
    parser.add_argument("--skip-archive", action="store_true")
    parser.add_argument("--archive-copies", type=int, default=ARCHIVE_COPIES,
                        help="copies of each corpus file in the archive benchmark")
    parser.add_argument("--linear", type=float, nargs="*", default=list(LINEAR_MB), metavar="MB",
                        help="file sizes of the linear-cost table (none: skip it)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    for size in args.sizes:
        # generate in a child process, so that this one stays small while it measures
        listing = subprocess.run([sys.executable, str(HERE / "generate.py"), str(args.out / "inputs"),
                                  "--polygons", str(size)], capture_output=True, text=True, check=True)
        written = [Path(line.split("\t")[0]) for line in listing.stdout.splitlines()]
        files += [p for p in written if not p.name.endswith(".bin")]
    reader = compile_reader(args.out)
    report = ["## Files", "", *bench_files(files, reader, args.rounds)]
    if not args.skip_write:
        report += ["", "## Write", "", *bench_write(files, args.rounds, args.out)]
    if not args.skip_export:
        report += ["", "## Export", "", *bench_export(files, args.rounds, args.out)]
    if args.linear:
        report += ["", "## Linear cost", "", *bench_linear(args.out, args.rounds, args.linear)]
    if not args.skip_startup:
        report += ["", "## Start-up", "", *bench_startup(args.rounds, args.out)]
    if not args.skip_batch:
        report += ["", "## Batches and cache", "", *bench_batch(args.out, args.rounds, args.batch)]
    if not args.skip_archive:
        report += ["", "## An archive of real-size exports", "", *bench_archive(args.out, reader, args.rounds, args.archive_copies)]
    text = "\n".join(report) + "\n"
    (args.out / "report.md").write_text(text)
    print()
    print(text)


if __name__ == "__main__":
    main()
