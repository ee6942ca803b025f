#!/usr/bin/python3
"""Peer benchmark (make bench-peers; not a test, not part of CI): the stack's Google Benchmark
figures against small_gicp, kiss-icp and laser_geometry on the same clouds and scans.

Rounds (--rounds, default 3) interleave the two sides: the stack's map-maintenance benchmarks
(both cores), the Python peers (2 threads), then the single-core rows pinned to core 0 with
taskset for both sides (assembler vs laser_geometry, MB3D). Every figure is the median over the
rounds of a mean per call, wall time; the ratio is peer / stack of those medians, so only figures of
one run are compared (the machine may be busy). The table goes to stdout and, atomically, to
--output (default build/bench/peers.md).

Run by tools/bench_peers.sh with the interpreter of build/peers-venv (small_gicp, kiss-icp from
PyPI; numpy from Debian through --system-site-packages).
"""

import argparse
import datetime
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def die(message):
    print("bench-peers: error: " + message, file=sys.stderr)
    sys.exit(1)


try:
    import numpy as np
except ImportError:
    die("numpy is missing: run through tools/bench_peers.sh (make bench-peers), whose venv sees "
        "Debian's python3-numpy")
try:
    import small_gicp
    from kiss_icp.mapping import VoxelHashMap
    from kiss_icp.registration import Registration
    from kiss_icp.voxelization import voxel_down_sample
except ImportError as e:
    die("a peer is missing (%s): run through tools/bench_peers.sh (make bench-peers), which "
        "installs small_gicp and kiss-icp into build/peers-venv" % e)

THREADS = 2  # the 2-thread rows: both peers' thread count (the stack uses every core by default)
PIN = ["taskset", "-c", "0"]  # the single-core rows, both sides

# small_gicp (1.0.1): GICP and point-to-plane ICP
SG_NEIGHBOURS = 20  # covariances / normals (small_gicp's default of estimate_*; the stack: 20)
SG_MAX_CORRESPONDENCE_M = 1.0  # small_gicp's default
SG_MAX_ITERATIONS = 100  # (default 20; point-to-plane on the car pair needs 23)
SG_CAR_VOXEL_M = 0.1  # source voxel: the stack's reading filter (car_park.yaml voxel_size_m)
SG_SWEEP_VOXEL_M = 0.2  # source voxel: the stack's reading filter (MapMaintenanceParams default)

# kiss-icp (1.3.0): its own rule voxel = max_range / 100, its first-frame threshold sigma = 2 m
# (initial_threshold; correspondences within 3 sigma, kernel sigma, as KissICP.register_frame),
# 500 iterations, convergence 1e-4, 20 points per voxel; the map gets the reference downsampled
# at voxel / 2, the source is downsampled at voxel / 2 then 1.5 voxel (KissICP.voxelize)
KISS_CAR_MAX_RANGE_M = 75.0  # the car pair's farthest point: 74.3 m
KISS_SWEEP_MAX_RANGE_M = 40.0  # the synthetic laser's range (asv_test::ScanPattern)
KISS_SIGMA_M = 2.0
KISS_MAX_ITERATIONS = 500
KISS_CONVERGENCE = 1e-4
KISS_POINTS_PER_VOXEL = 20

MB3D_REFERENCE = "robot_localization predict 2.6 us (issue 20, measured earlier)"


def log(message):
    print("bench-peers: " + message, file=sys.stderr, flush=True)


# --- Google Benchmark ---------------------------------------------------------------------------

UNIT_TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def run_gbench(binary, names, pin=False):
    """Runs the benchmarks `names` (exact) of `binary`; returns {name: entry} with real_ms added."""
    pattern = "^(" + "|".join(names) + ")$"
    cmd = (PIN if pin else []) + [binary, "--benchmark_format=json",
                                  "--benchmark_filter=" + pattern]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True)
    if proc.returncode != 0:
        die("%s exited with %d:\n%s" % (" ".join(cmd), proc.returncode, proc.stderr[-2000:]))
    try:
        report = json.loads(proc.stdout)
    except ValueError as e:
        die("%s: no JSON on stdout (%s):\n%s" % (binary, e, proc.stdout[-2000:]))
    out = {}
    for b in report.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration":
            continue
        if b.get("error_occurred"):
            die("%s %s: %s" % (binary, b["name"], b.get("error_message", "error")))
        b["real_ms"] = b["real_time"] * UNIT_TO_MS[b.get("time_unit", "ns")]
        out[b["name"]] = b
    missing = [n for n in names if n not in out]
    if missing:
        die("%s ran without %s (renamed?)" % (binary, ", ".join(missing)))
    return out


# --- geometry -----------------------------------------------------------------------------------

def pose_error(T, truth):
    """(translation error [cm], rotation error [deg]) of 4x4 T against truth."""
    dt = 100.0 * float(np.linalg.norm(T[:3, 3] - truth[:3, 3]))
    R = T[:3, :3] @ truth[:3, :3].T
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (float(np.trace(R)) - 1.0) / 2.0))))
    return dt, angle


def normal_error(estimated, exact):
    """Mean angle [deg] between estimated and exact normals (sign-free), share above 5 deg."""
    n = np.asarray(estimated, dtype=np.float64)[:, :3]
    length = np.linalg.norm(n, axis=1)
    valid = np.isfinite(length) & (length > 0.5)
    c = np.abs(np.sum(n[valid] * exact[valid], axis=1) / length[valid])
    angles = np.degrees(np.arccos(np.clip(c, 0.0, 1.0)))
    return float(angles.mean()), float((angles > 5.0).mean()), int((~valid).sum())


def load_text_cloud(path):
    """x y z of a car park CSV (as asv_map_maintenance's loadTextCloud: commas or spaces, an
    optional header line, 3 or 6 columns)."""
    rows = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            fields = line.replace(",", " ").split()
            if not fields:
                continue
            try:
                rows.append([float(v) for v in fields[:3]])
            except ValueError:
                if number == 1:
                    continue
                raise
    return np.array(rows, dtype=np.float64)


def car_truth(real_dir):
    """carCloudList.csv's transform of car_cloud401 (maps 401 into 400's frame)."""
    with open(os.path.join(real_dir, "carCloudList.csv")) as f:
        for line in f:
            fields = [v.strip() for v in line.split(",")]
            if fields[0] == "car_cloud401.csv":
                return np.array([float(v) for v in fields[1:17]]).reshape(4, 4)
    die("%s/carCloudList.csv has no row for car_cloud401.csv" % real_dir)


def time_call(fn, min_seconds=1.0, min_calls=3, max_calls=50):
    """Mean wall time [ms] per call after one untimed warm-up call, and the last call's result."""
    result = fn()
    calls, start = 0, time.perf_counter()
    while True:
        result = fn()
        calls += 1
        elapsed = time.perf_counter() - start
        if calls >= max_calls or (calls >= min_calls and elapsed >= min_seconds):
            return 1e3 * elapsed / calls, result


# --- peers --------------------------------------------------------------------------------------

class SmallGicpTarget:
    """A prepared small_gicp target (not timed, as the stack's map): points, k-d tree, normals and
    covariances."""

    def __init__(self, points):
        self.cloud = small_gicp.PointCloud(points)
        self.tree = small_gicp.KdTree(self.cloud, THREADS)
        small_gicp.estimate_normals_covariances(self.cloud, self.tree, SG_NEIGHBOURS, THREADS)


def small_gicp_registration(target, source_points, voxel_m, kind):
    def run():
        source = small_gicp.voxelgrid_sampling(source_points, voxel_m, THREADS)
        if kind == "GICP":
            small_gicp.estimate_covariances(source, None, SG_NEIGHBOURS, THREADS)
        r = small_gicp.align(target.cloud, source, target.tree, np.eye(4), kind,
                             SG_MAX_CORRESPONDENCE_M, THREADS, SG_MAX_ITERATIONS)
        return r.T_target_source, r.iterations, r.converged
    return run


class KissTarget:
    def __init__(self, points, max_range_m):
        self.voxel = max_range_m / 100.0
        self.map = VoxelHashMap(self.voxel, 1e9, KISS_POINTS_PER_VOXEL)
        self.map.add_points(voxel_down_sample(points, 0.5 * self.voxel))
        self.registration = Registration(KISS_MAX_ITERATIONS, KISS_CONVERGENCE, THREADS)


def kiss_registration(target, source_points):
    def run():
        frame = voxel_down_sample(source_points, 0.5 * target.voxel)
        source = voxel_down_sample(frame, 1.5 * target.voxel)
        T = target.registration.align_points_to_map(source, target.map, np.eye(4),
                                                    3.0 * KISS_SIGMA_M, KISS_SIGMA_M)
        return T, None, None
    return run


def small_gicp_preparation(points_cloud, covariances):
    def run():
        tree = small_gicp.KdTree(points_cloud, THREADS)
        if covariances:
            small_gicp.estimate_normals_covariances(points_cloud, tree, SG_NEIGHBOURS, THREADS)
        else:
            small_gicp.estimate_normals(points_cloud, tree, SG_NEIGHBOURS, THREADS)
        return tree
    return run


# --- table --------------------------------------------------------------------------------------

def fmt_time(ms):
    if ms is None:
        return "-"
    if ms < 1.0:
        return "%.3g us" % (ms * 1e3)
    if ms >= 1000.0:
        return "%.3g s" % (ms / 1e3)
    return "%.3g ms" % ms


def median(values):
    return statistics.median(values) if values else None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(
        __file__))), help="repository root (devel/lib/<pkg>/ holds the stack's benchmarks)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--output", help="markdown table (default ROOT/build/bench/peers.md)")
    args = parser.parse_args()
    if args.rounds < 1:
        die("--rounds must be >= 1")
    root = os.path.abspath(args.root)
    output = args.output or os.path.join(root, "build", "bench", "peers.md")
    if shutil.which("taskset") is None:
        die("taskset (util-linux) is missing: the single-core rows pin both sides to core 0")

    lib = os.path.join(root, "devel", "lib")
    bench_map = os.path.join(lib, "asv_map_maintenance", "bench_asv_map_maintenance")
    bench_asm = os.path.join(lib, "asv_laser_assembler", "bench_laser_assembler")
    bench_pipe = os.path.join(lib, "asv_laser_assembler", "bench_laser_assembler_pipeline")
    bench_lg = os.path.join(lib, "asv_laser_assembler", "bench_laser_geometry_peer")
    bench_est = os.path.join(lib, "asv_estimation", "bench_asv_estimation")
    for b in (bench_map, bench_asm, bench_pipe):
        if not os.access(b, os.X_OK):
            die("%s is not built (make build)" % b)
    have_lg = os.access(bench_lg, os.X_OK)
    have_est = os.access(bench_est, os.X_OK)
    if not have_lg:
        log("bench_laser_geometry_peer is not built (laser_geometry was not found at configure "
            "time; Debian: liblaser-geometry-dev): the assembler rows have no peer")

    shared = os.environ.get("ASV_SHARED_DIR", "")
    real_dir = os.path.join(shared, "data", "real") if shared else ""
    have_real = bool(shared) and all(
        os.path.isfile(os.path.join(real_dir, f))
        for f in ("car_cloud400.csv", "car_cloud401.csv", "carCloudList.csv"))
    real_skip = "skipped: no $ASV_SHARED_DIR/data/real (%s)" % (real_dir or "ASV_SHARED_DIR unset")
    if not have_real:
        log("car pair rows %s: set ASV_SHARED_DIR to the folder holding "
            "data/real/car_cloud400.csv, car_cloud401.csv and carCloudList.csv" % real_skip)

    load_start = os.getloadavg()
    started = datetime.datetime.now()

    # The stack's synthetic clouds (the same as its benchmarks use).
    os.makedirs(os.path.join(root, "build", "bench"), exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="peer_clouds.",
                                     dir=os.path.join(root, "build", "bench")) as clouds:
        log("exporting the stack's synthetic clouds")
        proc = subprocess.run([bench_map, "--export_clouds=" + clouds], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, universal_newlines=True)
        if proc.returncode != 0:
            die("%s --export_clouds failed (%d):\n%s" % (bench_map, proc.returncode, proc.stderr))
        map_points = np.load(os.path.join(clouds, "map_points.npy")).astype(np.float64)
        map_normals = np.load(os.path.join(clouds, "map_normals.npy")).astype(np.float64)
        stack_normals = np.load(os.path.join(clouds, "map_normals_estimated.npy"))
        sweep_points = np.load(os.path.join(clouds, "sweep_points.npy")).astype(np.float64)
        sweep_truth = np.loadtxt(os.path.join(clouds, "sweep_truth.txt"))

    log("preparing the peers' targets (not timed, as the stack's maps)")
    sweep_sg = SmallGicpTarget(map_points)
    sweep_kiss = KissTarget(map_points, KISS_SWEEP_MAX_RANGE_M)
    prep_cloud = small_gicp.PointCloud(map_points)

    def pose_accuracy(truth):
        return lambda result: pose_error(result[0], truth)

    def normal_accuracy(_):
        return normal_error(prep_cloud.normals(), map_normals)[:2]

    peers2 = []  # (key, callable, accuracy of its result), 2 threads
    map_names = ["BM_IcpSweepAgainstMap/1000000", "BM_MapPreparation1M", "BM_DynamicUpdate1M"]
    if have_real:
        car_ref = load_text_cloud(os.path.join(real_dir, "car_cloud400.csv"))
        car_read = load_text_cloud(os.path.join(real_dir, "car_cloud401.csv"))
        truth_401 = car_truth(real_dir)
        car_sg = SmallGicpTarget(car_ref)
        car_kiss = KissTarget(car_ref, KISS_CAR_MAX_RANGE_M)
        peers2 += [
            ("sg_gicp_car", small_gicp_registration(car_sg, car_read, SG_CAR_VOXEL_M, "GICP"),
             pose_accuracy(truth_401)),
            ("sg_plane_car",
             small_gicp_registration(car_sg, car_read, SG_CAR_VOXEL_M, "PLANE_ICP"),
             pose_accuracy(truth_401)),
            ("kiss_car", kiss_registration(car_kiss, car_read), pose_accuracy(truth_401)),
        ]
        map_names.append("BM_CarPark401Onto400")
    peers2 += [
        ("sg_gicp_sweep", small_gicp_registration(sweep_sg, sweep_points, SG_SWEEP_VOXEL_M, "GICP"),
         pose_accuracy(sweep_truth)),
        ("sg_plane_sweep",
         small_gicp_registration(sweep_sg, sweep_points, SG_SWEEP_VOXEL_M, "PLANE_ICP"),
         pose_accuracy(sweep_truth)),
        ("kiss_sweep", kiss_registration(sweep_kiss, sweep_points), pose_accuracy(sweep_truth)),
        ("sg_prep_normals", small_gicp_preparation(prep_cloud, False), normal_accuracy),
        ("sg_prep_normals_cov", small_gicp_preparation(prep_cloud, True), normal_accuracy),
    ]
    asm_names = ["BM_AssembleScan1081", "BM_AssembleScan1081WithoutRays"]

    stack = {}  # benchmark name -> [entry per round]
    peer_ms = {}  # key -> [ms per round]
    peer_acc = {}  # key -> [accuracy tuple per round]
    for r in range(1, args.rounds + 1):
        log("round %d/%d: stack, all cores (bench_asv_map_maintenance)" % (r, args.rounds))
        for name, b in run_gbench(bench_map, map_names).items():
            stack.setdefault(name, []).append(b)
        log("round %d/%d: peers, %d threads" % (r, args.rounds, THREADS))
        for key, fn, accuracy in peers2:
            ms, result = time_call(fn)
            peer_ms.setdefault(key, []).append(ms)
            peer_acc.setdefault(key, []).append(accuracy(result))
        log("round %d/%d: single core (taskset -c 0), stack then peer" % (r, args.rounds))
        singles = [(bench_asm, asm_names),
                   (bench_pipe, ["BM_PipelineScan1081", "BM_PipelineScan1081WithRays"])]
        if have_est:
            singles.append((bench_est, ["BM_Mb3dPredictionStep"]))
        if have_lg:
            singles.append((bench_lg, ["BM_LaserGeometryScan1081"]))
        for binary, names in singles:
            for name, b in run_gbench(binary, names, pin=True).items():
                stack.setdefault(name, []).append(b)

    def times(name):
        return [b["real_ms"] for b in stack.get(name, [])]

    def stack_ms(name):
        return median(times(name))

    def counter(name, key):
        values = [b[key] for b in stack.get(name, []) if key in b]
        return median(values) if values else None

    def per_round(num, den):
        return ", ".join("%.2f" % (n / d) for n, d in zip(num, den)) if num and den else "-"

    def peer_accuracy(key, fmt):
        runs = peer_acc[key]
        return fmt % tuple(median([run[i] for run in runs]) for i in range(len(runs[0])))

    pose_fmt = "%.3g cm / %.3g deg"
    normals_fmt = "normals %.2f deg mean off, %.2f %% > 5 deg"

    def stack_pose(name):
        return pose_fmt % (counter(name, "trans_err_cm"), counter(name, "rot_err_deg"))

    rows = []  # figure, peer, stack, peer time, ratio, stack accuracy, peer accuracy, per round

    def peer_row(figure, peer, stack_name, key, stack_acc, acc_fmt):
        s, p = stack_ms(stack_name), median(peer_ms[key])
        acc = peer_accuracy(key, acc_fmt) if acc_fmt else "-"
        rows.append([figure, peer, fmt_time(s), fmt_time(p), "**%.2f**" % (p / s), stack_acc, acc,
                     per_round(peer_ms[key], times(stack_name))])

    car = "1 car pair 401 -> 400, identity guess (%d threads)" % THREADS
    car_peers = [("small_gicp GICP", "sg_gicp_car"),
                 ("small_gicp point-to-plane", "sg_plane_car"),
                 ("kiss-icp (voxel %.2f m)" % (KISS_CAR_MAX_RANGE_M / 100), "kiss_car")]
    for peer, key in car_peers:
        if have_real:
            peer_row(car, peer, "BM_CarPark401Onto400", key, stack_pose("BM_CarPark401Onto400"),
                     pose_fmt)
        else:
            rows.append([car, peer, real_skip, "-", "-", "-", "-", "-"])
    sweep = "2 30k sweep vs 1M-point map, identity guess (%d threads)" % THREADS
    bm_sweep = "BM_IcpSweepAgainstMap/1000000"
    for peer, key in [("small_gicp GICP", "sg_gicp_sweep"),
                      ("small_gicp point-to-plane", "sg_plane_sweep"),
                      ("kiss-icp (voxel %.2f m)" % (KISS_SWEEP_MAX_RANGE_M / 100), "kiss_sweep")]:
        peer_row(sweep, peer, bm_sweep, key, stack_pose(bm_sweep), pose_fmt)
    prep = "3 1M-point map: k-d tree + every normal, %d neighbours (%d threads)" % (
        SG_NEIGHBOURS, THREADS)
    stack_normals_acc = normals_fmt % tuple(normal_error(stack_normals, map_normals)[:2])
    for peer, key in [("small_gicp KdTree + estimate_normals", "sg_prep_normals"),
                      ("small_gicp KdTree + estimate_normals_covariances", "sg_prep_normals_cov")]:
        peer_row(prep, peer, "BM_MapPreparation1M", key, stack_normals_acc, normals_fmt)
    dyn = stack_ms("BM_DynamicUpdate1M")
    rows.append(["4 P(dynamic) update, 30k sweep, 1M-point map (all cores)", "none",
                 fmt_time(dyn), "-",
                 "- (absolute; target <= 50 ms: %s)" % ("met" if dyn <= 50.0 else "missed"),
                 "%.0fk map points updated" % (counter("BM_DynamicUpdate1M", "updated") / 1e3),
                 "-", "stack: " + ", ".join(fmt_time(t) for t in times("BM_DynamicUpdate1M"))])
    asm = "5 assembler, 1081-beam scan, ~400 returns (1 core)"
    rays = counter("BM_AssembleScan1081", "no_return_rays_per_scan")
    pipeline_points = [b["points"] / b["iterations"] for b in stack["BM_PipelineScan1081"]]
    for name, what, points in (
            ("BM_AssembleScan1081", "core, + %.0f rays without return" % rays,
             counter("BM_AssembleScan1081", "points_per_scan")),
            ("BM_AssembleScan1081WithoutRays", "core, cloud only (no_return_rays off)",
             counter("BM_AssembleScan1081WithoutRays", "points_per_scan")),
            ("BM_PipelineScan1081", "nodelet pipeline, no consumer of the rays (not made)",
             median(pipeline_points)),
            ("BM_PipelineScan1081WithRays", "nodelet pipeline, rays consumed",
             median(pipeline_points))):
        figure = "%s: %s" % (asm, what)
        acc = "%.0f points/scan" % points
        if have_lg:
            lg = "BM_LaserGeometryScan1081"
            s, p = stack_ms(name), stack_ms(lg)
            rows.append([figure, "laser_geometry + tf2 BufferCore", fmt_time(s), fmt_time(p),
                         "**%.2f**" % (p / s), acc,
                         "%.0f points/scan" % counter(lg, "points_per_scan"),
                         per_round(times(lg), times(name))])
        else:
            rows.append([figure, "laser_geometry: not built (not found at configure time)",
                         fmt_time(stack_ms(name)), "-", "-", acc, "-", "-"])
    mb3d = "6 MB3D prediction step (1 core)"
    if have_est:
        rows.append([mb3d, MB3D_REFERENCE, fmt_time(stack_ms("BM_Mb3dPredictionStep")), "2.6 us",
                     "- (reference not re-measured: robot_localization is not installable from "
                     "the allowed registries)", "-", "-",
                     "stack: " + ", ".join(fmt_time(t) for t in times("BM_Mb3dPredictionStep"))])
    else:
        rows.append([mb3d, MB3D_REFERENCE, "skipped: bench_asv_estimation not built", "2.6 us",
                     "-", "-", "-", "-"])

    # Settings and provenance under the table.
    def git(*a):
        try:
            return subprocess.run(["git", "-C", root] + list(a), stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, universal_newlines=True,
                                  check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return "?"
    commit = git("rev-parse", "--short", "HEAD")
    dirty = " + uncommitted changes" if git("status", "--porcelain", "--untracked-files=no") else ""
    try:
        from importlib.metadata import version
        versions = "small_gicp %s, kiss-icp %s" % (version("small_gicp"), version("kiss-icp"))
    except Exception:  # noqa: BLE001 (metadata is informative only)
        versions = "small_gicp ?, kiss-icp ?"
    sg_settings = ("max. correspondence %.1f m, %d iterations max., %d threads"
                   % (SG_MAX_CORRESPONDENCE_M, SG_MAX_ITERATIONS, THREADS))
    header = ["figure", "peer", "stack", "peer time", "peer / stack", "stack accuracy",
              "peer accuracy", "peer / stack per round"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    notes = [
        "%s, commit %s%s; %s; %d rounds (stack then peers, each round), median per figure of a "
        "mean per call, wall time; %s, %d cores; load average %.2f at the start, %.2f at the end."
        % (started.strftime("%Y-%m-%d %H:%M"), commit, dirty, versions, args.rounds,
           platform.processor() or platform.machine(), os.cpu_count() or 0, load_start[0],
           os.getloadavg()[0]),
        "peer / stack > 1: the stack is faster. Errors against the ground truth (car pair: "
        "carCloudList.csv; sweep: the inverse of the prior error sweep30k() applies). The stack's "
        "timed part is registerPoints (reading filter + ICP) on a prepared map; the peers' is the "
        "source's preprocessing + registration on a prepared target.",
        "small_gicp: target = every reference/map point with a KdTree and normals + covariances "
        "from %d neighbours (not timed); source voxel %.2f m (car) / %.2f m (sweep), the stack's "
        "reading filter, + covariances from %d neighbours (GICP only); %s; identity guess; default "
        "convergence (0.1 deg, 1 mm)." % (SG_NEIGHBOURS, SG_CAR_VOXEL_M, SG_SWEEP_VOXEL_M,
                                          SG_NEIGHBOURS, sg_settings),
        "kiss-icp: Registration.align_points_to_map on a VoxelHashMap of the reference; voxel = "
        "max_range / 100 (kiss-icp's rule; %.0f m car, %.0f m sweep), %d points per voxel, map fed "
        "the reference downsampled at voxel / 2, source at voxel / 2 then 1.5 voxel; first-frame "
        "threshold sigma %.1f m (correspondences within 3 sigma, kernel sigma), %d iterations max., "
        "convergence %g, %d threads; identity guess." % (
            KISS_CAR_MAX_RANGE_M, KISS_SWEEP_MAX_RANGE_M, KISS_POINTS_PER_VOXEL, KISS_SIGMA_M,
            KISS_MAX_ITERATIONS, KISS_CONVERGENCE, THREADS),
        "Map preparation: small_gicp builds its KdTree and estimates from %d neighbours (no "
        "radius limit) on the same %d points; the stack's PointMap::rebuildIndex() uses "
        "normal_knn 20 within 1 m. Normal errors against the exact surface normals of the "
        "synthetic scene." % (SG_NEIGHBOURS, len(map_points)),
        "Assembler: both sides pinned to core 0 (taskset); laser_geometry's "
        "transformLaserScanToPointCloud (intensity + timestamp channels, cut-off at the "
        "assembler's range_max) with a tf2::BufferCore holding the true laser pose at the first "
        "and last beam of each scan; the stack interpolates encoder and pose per beam.",
    ]
    text = "\n".join(lines) + "\n\n" + "\n\n".join(notes) + "\n"
    print(text)
    out_dir = os.path.dirname(os.path.abspath(output))
    os.makedirs(out_dir, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".peers.", suffix=".md.tmp", dir=out_dir)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, output)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    log("table written to %s" % output)


if __name__ == "__main__":
    main()
