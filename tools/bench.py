#!/usr/bin/python3
"""Benchmark a blastsph case on 1 and 2 threads: speed, peak memory, thread reproducibility.

Usage:
    /usr/bin/python3 tools/bench.py --exe build/blastsph [--case cases/tnt_slab_2d.toml]
        [--end-time 2e-6] [--threads 1,2] [--repeat 1] [--out docs/benchmarks_raw.json]

What it does:
  * writes a temporary copy of the case with end_time shortened (default 2e-6 s) and VTU
    output off ([output] vtu = false); material data-file paths are made absolute so the copy
    works from /tmp;
  * runs ``blastsph run COPY -o DIR -q --threads N`` for each thread count under
    ``/usr/bin/time -v`` (peak RSS = "Maximum resident set size"); with --repeat R it runs
    R rounds of one run per thread count, interleaved so that every count sees the machine's
    changing speed alike, and reports each count's fastest run (all are kept in the JSON);
  * reads each run's summary.json (particles, steps, wall_time_s, particle_steps_per_s,
    pair_interactions_per_s, energy drift);
  * compares the gauge CSV files of the runs byte for byte (1- vs 2-thread bitwise identity);
  * measures what the machine itself allows (--capacity, on by default when the first two
    thread counts are 1 and 2): after each round of runs it starts two one-thread runs at once,
    as two independent processes that share nothing, and takes their summed speed relative to
    the fastest lone one-thread run, 1-thread wall x (1/wall_a + 1/wall_b). Two real cores give
    about 2; two virtual CPUs that share a core, or a busy neighbour on the host, give less, and
    a two-thread run can hardly get more from its second thread than that (it is not a strict
    bound: two processes hold two copies of the data in the shared cache, the threads one;
    docs/benchmarks.md, 2026-12-20).
    The highest of the rounds is reported beside the speed-up;
  * prints a summary and a markdown table row, and writes the JSON;
  * with --record FILE (``make bench`` records the slab in docs/benchmarks.md) appends that row
    to the table of FILE's section "## `make bench` log", which it starts at the end of FILE the
    first time. The rest of FILE is left byte for byte as it was, and FILE is replaced in one
    step (a temporary file renamed over it), so an interrupted run cannot leave it half-written.

Timings depend on the load of the machine: the JSON records the load average before and
after. Memory is the peak RSS of the whole process (executable, libraries and buffers
included), so bytes per particle overstates the per-particle storage for small cases;
``blastsph check``'s own estimate is recorded next to it.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import filecmp
import hashlib
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from plotlib import find_exe, load_case, read_summary, repo_root, write_case  # noqa: E402

_RSS_RE = re.compile(r"Maximum resident set size \(kbytes\):\s*(\d+)")
_ELAPSED_RE = re.compile(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\):\s*([0-9:.]+)")
_CHECK_MEM_RE = re.compile(r"estimated memory:\s*([0-9.eE+-]+)\s*MB\s*\(([0-9.eE+-]+)\s*bytes per particle\)")


def _elapsed_s(s):
    parts = [float(x) for x in s.split(":")]
    sec = 0.0
    for p in parts:
        sec = sec * 60 + p
    return sec


def machine_info():
    info = {"hostname": platform.node(), "platform": platform.platform(), "python": platform.python_version(),
            "cpu_count": os.cpu_count()}
    try:
        info["nproc"] = int(subprocess.run(["nproc"], capture_output=True, text=True, check=True).stdout)
    except (OSError, subprocess.CalledProcessError, ValueError):
        info["nproc"] = len(os.sched_getaffinity(0))
    models = []
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                models.append(line.split(":", 1)[1].strip())
    except OSError:
        pass
    info["cpu_model"] = models[0] if models else platform.processor() or "unknown"
    info["cpu_models_distinct"] = sorted(set(models))
    try:
        mem = Path("/proc/meminfo").read_text().splitlines()[0]
        info["mem_total_kB"] = int(mem.split()[1])
    except (OSError, IndexError, ValueError):
        pass
    return info


def exe_info(exe):
    st = Path(exe).stat()
    out = {"path": str(exe), "size_bytes": st.st_size,
           "mtime": _dt.datetime.fromtimestamp(st.st_mtime).isoformat(timespec="seconds")}
    try:
        h = hashlib.sha256(Path(exe).read_bytes()).hexdigest()
        out["sha256"] = h[:16]
    except OSError:
        pass
    return out


def git_info():
    root = repo_root()
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip() != ""
        return {"commit": head, "dirty_worktree": dirty}
    except (OSError, subprocess.CalledProcessError):
        return {}


def make_case_copy(case_path, end_time, dest):
    case = load_case(case_path)
    case.setdefault("case", {})["end_time"] = float(end_time)
    out = case.setdefault("output", {})
    out["vtu"] = False
    if "times" in out:  # output times past the end are pointless (and harmless); keep the rest
        out["times"] = [t for t in out["times"] if float(t) <= end_time] or [float(end_time)]
    header = (f"benchmark copy of {Path(case_path).resolve()} written by tools/bench.py:\n"
              f"end_time = {end_time:g} s, [output] vtu = false")
    return write_case(case, dest, case_path=case_path, header=header)


def check_estimate(exe, case_copy):
    res = subprocess.run([str(exe), "check", str(case_copy)], capture_output=True, text=True)
    m = _CHECK_MEM_RE.search(res.stdout + res.stderr)
    out = {"returncode": res.returncode}
    if m:
        out["estimated_memory_MB"] = float(m.group(1))
        out["estimated_bytes_per_particle"] = float(m.group(2))
    return out


def run_command(exe, case_copy, out_dir, threads):
    return [str(exe), "run", str(case_copy), "-o", str(out_dir), "-q", "--threads", str(threads)]


def check_returncode(cmd, returncode, stdout, stderr):
    if returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({returncode}):\n{stdout[-3000:]}{stderr[-3000:]}")


def run_once(exe, case_copy, out_dir, threads, use_time, env=None):
    cmd = run_command(exe, case_copy, out_dir, threads)
    if use_time:
        cmd = ["/usr/bin/time", "-v"] + cmd
    t0 = time.perf_counter()
    res = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    check_returncode(cmd, res.returncode, res.stdout, res.stderr)
    rec = {"threads": threads, "command": " ".join(cmd), "process_wall_s": wall}
    m = _RSS_RE.search(res.stderr)
    if m:
        rec["peak_rss_bytes"] = int(m.group(1)) * 1024
    m = _ELAPSED_RE.search(res.stderr)
    if m:
        rec["time_elapsed_s"] = _elapsed_s(m.group(1))
    s = read_summary(out_dir)
    rec["summary"] = s
    return rec


def run_concurrently(exe, case_copy, out_dirs, env):
    """Start one one-thread run per directory at once; their solver wall times (summary.json)."""
    procs = []
    for d in out_dirs:
        if d.exists():
            shutil.rmtree(d)
        cmd = run_command(exe, case_copy, d, 1)
        procs.append((cmd, subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)))
    for cmd, p in procs:
        out, err = p.communicate()
        check_returncode(cmd, p.returncode, out, err)
    return [read_summary(d)["wall_time_s"] for d in out_dirs]


def machine_capacity(lone, concurrent):
    """The summed speed of one-thread runs started together, relative to the fastest lone one:
    lone x sum(1 / wall) per round (2 for two independent cores), and the highest round's."""
    per_round = [lone * sum(1.0 / w for w in walls) for walls in concurrent]
    return {"lone_one_thread_wall_s": lone, "concurrent_walls_s": concurrent, "per_round": per_round,
            "best": max(per_round)}


def gauge_files(run_dir):
    return {p.name: p for p in sorted((Path(run_dir) / "gauges").glob("*.csv"))}


def compare_gauges(a, b):
    ga, gb = gauge_files(a), gauge_files(b)
    names = sorted(set(ga) | set(gb))
    per = {}
    for n in names:
        if n not in ga or n not in gb:
            per[n] = "missing in one run"
        else:
            per[n] = "identical" if filecmp.cmp(ga[n], gb[n], shallow=False) else "different"
    identical = bool(names) and all(v == "identical" for v in per.values())
    return {"files": per, "bitwise_identical": identical, "compared": len(names)}


def first_difference(a, b, name):
    """Where two gauge CSVs first differ (line number, both lines), for the report."""
    la = Path(a, "gauges", name).read_text().splitlines()
    lb = Path(b, "gauges", name).read_text().splitlines()
    for i, (x, y) in enumerate(zip(la, lb)):
        if x != y:
            return {"line": i + 1, "a": x, "b": y}
    if len(la) != len(lb):
        return {"line": min(len(la), len(lb)) + 1, "a_lines": len(la), "b_lines": len(lb)}
    return None


LOG_HEADING = "## `make bench` log"
MARKDOWN_HEADER = ("| date | commit | case | particles | steps (end time) | wall 1 / 2 threads (s) | speed-up | "
                   "machine's capacity | "
                   "particle-steps/s, 1 / 2 threads | pair interactions/s, 1 / 2 threads | peak RSS (MB) | "
                   "bytes/particle | 1 vs 2 threads bitwise | machine |")
LOG_INTRO = ("Rows appended by `make bench` (`tools/bench.py --record docs/benchmarks.md`): the paper-resolution "
             "slab to 2 us without VTU, the fastest of three runs per thread count. Wall time is the solver's "
             "(summary.json), peak RSS the larger of the two runs' (`/usr/bin/time -v`). The machine's capacity "
             "is what two one-thread runs at once achieve together, relative to one alone (about the most the "
             "second thread could give; tools/bench.py --help).")


def record_row(path, row):
    """Append `row` to the table under LOG_HEADING in the markdown file `path` (the section and
    its table header are added at the end of the file the first time). Everything else in the
    file stays as it was; the new text replaces the file in one rename."""
    text = path.read_text() if path.exists() else ""
    sep = "|" + "|".join(["---"] * (MARKDOWN_HEADER.count("|") - 1)) + "|"
    lines = text.split("\n")
    if LOG_HEADING not in lines:
        block = f"{LOG_HEADING}\n\n{LOG_INTRO}\n\n{MARKDOWN_HEADER}\n{sep}\n{row}\n"
        text = (text.rstrip("\n") + "\n\n" + block) if text.strip() else block
    else:
        # the row goes after the last table line of the section (the section ends at the next heading)
        start = lines.index(LOG_HEADING)
        end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("#")), len(lines))
        table = [i for i in range(start + 1, end) if lines[i].startswith("|")]
        if not table:
            raise SystemExit(f"{path}: section '{LOG_HEADING}' has no table to append to")
        if lines[table[0]] != MARKDOWN_HEADER:
            raise SystemExit(f"{path}: the table of section '{LOG_HEADING}' has other columns than this "
                             f"version of tools/bench.py writes; start a new section or move the old table")
        lines.insert(table[-1] + 1, row)
        text = "\n".join(lines)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", help="blastsph executable (default: <repo>/build/blastsph)")
    ap.add_argument("--case", default=str(repo_root() / "cases" / "tnt_slab_2d.toml"))
    ap.add_argument("--end-time", type=float, default=2e-6, help="shortened end time (s), default 2e-6")
    ap.add_argument("--threads", default="1,2", help="comma-separated thread counts (default 1,2)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per thread count; the fastest is reported")
    ap.add_argument("--out", default=str(repo_root() / "docs" / "benchmarks_raw.json"),
                    help="JSON written here (default docs/benchmarks_raw.json; '-' for none)")
    ap.add_argument("--record", metavar="FILE",
                    help="append the result row to the '## `make bench` log' table of this markdown file")
    ap.add_argument("--workdir", help="where the case copy and runs go (default a fresh temporary directory)")
    ap.add_argument("--keep", action="store_true", help="keep the work directory")
    ap.add_argument("--capacity", action=argparse.BooleanOptionalAction, default=None,
                    help="measure the machine's capacity for two one-thread runs at once after each round "
                         "(default: on when the first two thread counts are 1 and 2)")
    ap.add_argument("--env", action="append", default=[], metavar="KEY=VALUE",
                    help="extra environment for the runs, e.g. OMP_WAIT_POLICY=passive (repeatable)")
    args = ap.parse_args(argv)

    exe = find_exe(args.exe)
    env = dict(os.environ)
    extra_env = dict(kv.split("=", 1) for kv in args.env)
    env.update(extra_env)
    case_path = Path(args.case).resolve()
    threads = [int(x) for x in args.threads.split(",") if x.strip()]
    use_time = Path("/usr/bin/time").exists()
    if not use_time:
        print("warning: /usr/bin/time not found: no peak-memory figure")
    work = Path(args.workdir) if args.workdir else Path(tempfile.mkdtemp(prefix="blastsph_bench_"))
    work.mkdir(parents=True, exist_ok=True)
    case_copy = make_case_copy(case_path, args.end_time, work / f"{case_path.stem}_bench.toml")
    print(f"case copy: {case_copy}")
    est = check_estimate(exe, case_copy)
    load_before = os.getloadavg()
    ncpu = len(os.sched_getaffinity(0))
    if load_before[0] > ncpu - 0.5:
        print(f"warning: load average {load_before[0]:.2f} on {ncpu} cores: other work competes for the CPUs, "
              "timings (and the thread speed-up above all) are unreliable")
    capacity_on = args.capacity if args.capacity is not None else threads[:2] == [1, 2]
    runs = []
    best = {}
    concurrent = []  # per round: the solver wall times of two one-thread runs at once
    for r in range(args.repeat):  # rounds: each thread count once, then the capacity probe
        for n in threads:
            d = work / f"run_t{n}_{r}"
            if d.exists():
                shutil.rmtree(d)
            print(f"running {n} thread(s), repeat {r + 1}/{args.repeat} ...", flush=True)
            rec = run_once(exe, case_copy, d, n, use_time, env)
            rec["run_dir"] = str(d)
            rec["repeat"] = r
            runs.append(rec)
            s = rec["summary"]
            print(f"  wall {s.get('wall_time_s', float('nan')):.2f} s (process {rec['process_wall_s']:.2f} s), "
                  f"{s.get('steps')} steps, peak RSS {rec.get('peak_rss_bytes', 0) / 2 ** 20:.1f} MiB")
            if n not in best or s["wall_time_s"] < best[n]["summary"]["wall_time_s"]:
                best[n] = rec
        if capacity_on:
            print(f"running two one-thread runs at once, repeat {r + 1}/{args.repeat} ...", flush=True)
            walls = run_concurrently(exe, case_copy, [work / f"pair_{r}_a", work / f"pair_{r}_b"], env)
            concurrent.append(walls)
            print(f"  walls {walls[0]:.2f} s and {walls[1]:.2f} s")
    load_after = os.getloadavg()
    capacity = None
    if concurrent and 1 in best:
        capacity = machine_capacity(best[1]["summary"]["wall_time_s"], concurrent)

    results = {}
    for n, rec in best.items():
        s = rec["summary"]
        parts = int(s.get("particles", 0))
        rss = rec.get("peak_rss_bytes")
        results[str(n)] = {
            "threads": n, "threads_reported": s.get("threads"), "particles": parts, "steps": s.get("steps"),
            "end_time_s": s.get("end_time"), "status": s.get("status"),
            "wall_time_s": s.get("wall_time_s"), "process_wall_s": rec["process_wall_s"],
            "particle_steps_per_s": s.get("particle_steps_per_s"),
            "pair_interactions_per_s": s.get("pair_interactions_per_s"),
            "peak_rss_MB": rss / 1e6 if rss else None, "peak_rss_MiB": rss / 2 ** 20 if rss else None,
            "peak_rss_bytes_per_particle": rss / parts if rss and parts else None,
            "relative_energy_drift": s.get("relative_energy_drift"), "run_dir": rec["run_dir"]}
    speedup = None
    if len(threads) >= 2 and str(threads[0]) in results and str(threads[1]) in results:
        a, b = results[str(threads[0])], results[str(threads[1])]
        speedup = {"threads": [threads[0], threads[1]], "solver_wall": a["wall_time_s"] / b["wall_time_s"],
                   "process_wall": a["process_wall_s"] / b["process_wall_s"]}
    repro = None
    if len(best) >= 2:
        t0, t1 = threads[0], threads[1]
        ra, rb = best[t0]["run_dir"], best[t1]["run_dir"]
        repro = compare_gauges(ra, rb)
        repro["runs"] = [ra, rb]
        repro["threads"] = [t0, t1]
        diffs = {n: first_difference(ra, rb, n) for n, v in repro["files"].items() if v == "different"}
        if diffs:
            repro["first_differences"] = diffs
        ea, eb = best[t0]["summary"].get("end"), best[t1]["summary"].get("end")
        repro["summary_end_state_identical"] = ea == eb
        if repro["compared"] == 0:
            print("warning: the case has no gauges: nothing to compare for bitwise identity")

    now = _dt.datetime.now().astimezone()
    doc = {
        "date": now.isoformat(timespec="seconds"),
        "case": str(case_path), "case_copy": str(case_copy), "end_time_s": args.end_time, "vtu": False,
        "machine": machine_info(), "executable": exe_info(exe), "git": git_info(),
        "extra_env": extra_env,
        "omp_env": {k: v for k, v in env.items() if k.startswith(("OMP_", "GOMP_"))},
        "load_average_before": list(load_before), "load_average_after": list(load_after),
        "check_estimate": est, "results": results, "speedup": speedup, "capacity": capacity,
        "reproducibility": repro,
        "runs": [{k: v for k, v in r.items()} for r in runs],
    }

    # ---- report
    print()
    print(f"machine: {doc['machine']['cpu_model']}, nproc {doc['machine']['nproc']}, "
          f"load average before {load_before[0]:.2f}, after {load_after[0]:.2f}")
    for n, r in results.items():
        print(f"{n} thread(s): {r['particles']} particles, {r['steps']} steps, wall {r['wall_time_s']:.3f} s, "
              f"{r['particle_steps_per_s']:.4g} particle-steps/s, {r['pair_interactions_per_s']:.4g} pairs/s, "
              f"peak RSS {r['peak_rss_MB'] or float('nan'):.1f} MB "
              f"({r['peak_rss_bytes_per_particle'] or float('nan'):.0f} B/particle)")
    if "estimated_memory_MB" in est:
        print(f"blastsph check estimate: {est['estimated_memory_MB']:g} MB "
              f"({est['estimated_bytes_per_particle']:g} B/particle)")
    if speedup:
        print(f"speed-up {threads[0]} -> {threads[1]} threads: {speedup['solver_wall']:.2f} (solver wall time), "
              f"{speedup['process_wall']:.2f} (process)")
    if capacity:
        print(f"machine's capacity (two one-thread runs at once against one alone): {capacity['best']:.2f} "
              f"(rounds: {', '.join(f'{c:.2f}' for c in capacity['per_round'])})")
    if repro:
        print(f"gauge CSVs {threads[0]} vs {threads[1]} threads: "
              f"{'bitwise identical' if repro['bitwise_identical'] else 'DIFFERENT'} ({repro['files']})")
    r1 = results.get(str(threads[0]), {})
    row_head = MARKDOWN_HEADER
    sep = "|" + "|".join(["---"] * (row_head.count("|") - 1)) + "|"
    pair = [results.get(str(n), {}) for n in threads[:2]]

    def both(key, fmt):
        vals = [r.get(key) for r in pair]
        return " / ".join(format(v, fmt) if v else "-" for v in vals) if vals else "-"

    peak = max((r["peak_rss_MB"] for r in pair if r.get("peak_rss_MB")), default=None)
    bpp = max((r["peak_rss_bytes_per_particle"] for r in pair if r.get("peak_rss_bytes_per_particle")), default=None)
    g = doc["git"]
    commit = (g.get("commit", "-") + (" (modified)" if g.get("dirty_worktree") else "")) if g else "-"
    row = ("| {date} | {commit} | {case} | {p} | {st} ({et:g} µs) | {w} | {su} | {cap} | {pss} | {pis} | {mb} | {bpp} | "
           "{bit} | {cpu}, {np} cores, load {la:.1f}{env} |").format(
        date=now.strftime("%Y-%m-%d %H:%M"), commit=commit, case=case_path.stem, p=r1.get("particles"),
        st=r1.get("steps"), et=args.end_time * 1e6, w=both("wall_time_s", ".2f"),
        su=f"{speedup['solver_wall']:.2f}" if speedup else "-",
        cap=f"{capacity['best']:.2f}" if capacity else "-",
        pss=both("particle_steps_per_s", ".3g"), pis=both("pair_interactions_per_s", ".3g"),
        mb=f"{peak:.1f}" if peak else "-", bpp=f"{bpp:.0f}" if bpp else "-",
        bit=("yes" if repro["bitwise_identical"] else "no") if repro else "-",
        cpu=doc["machine"]["cpu_model"], np=doc["machine"]["nproc"], la=load_before[0],
        env="".join(f", {k}={v}" for k, v in extra_env.items()))
    doc["markdown_header"] = row_head
    doc["markdown_row"] = row
    print()
    print(row_head)
    print(sep)
    print(row)

    if args.record:
        record_row(Path(args.record), row)
        print(f"\nrecorded the row in {args.record} (section {LOG_HEADING})")
    if args.out and args.out != "-":
        outp = Path(args.out)
        outp.parent.mkdir(parents=True, exist_ok=True)
        outp.write_text(json.dumps(doc, indent=2) + "\n")
        print(f"\nwrote {outp}")
    if not args.keep and not args.workdir:
        shutil.rmtree(work, ignore_errors=True)
    elif args.keep:
        print(f"work directory kept: {work}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
