#!/usr/bin/env python3
"""The shore map judged on many seeds (`make seeds`): single sessions of windy_waves seeds 1-10
and calm_day seeds 1-5, and three-session chains (October, April, October) with other seed
triples, each simulated, processed by process_bag and scored by score_map against the scene truth.
Prints one Markdown table and writes it, with every run's folder, under the results directory.

Usage: run_seeds.py RESULTS_DIR [--jobs N] [--quick | --runs LIST] [--config HEADLESS_YAML]
                   [--min-sa PERCENT]
  --jobs    runs in parallel (default: the number of cores)
  --quick   windy_waves seeds 1-2 and one chain only (a smoke test of the table)
  --runs    only these, comma-separated: SCENARIO:SEED (a single session) or chain:A-B-C
  --min-sa  exit 1 when a run failed or its SA (static classified static, of the decided) is
            below PERCENT (the test of CI runs two unseen seeds this way)
  --config  process_bag's options (default launch_files/config/headless.yaml); its map.config
            also classifies the points for score_map
Run inside the devel environment (make seeds does that)."""
import argparse
import concurrent.futures
import os
import re
import subprocess
import sys

import yaml

EPOCHS = {"october": "2013-10-10T10:00:00Z", "april": "2014-04-16T10:00:00Z",
          "october2014": "2014-10-09T10:00:00Z"}
SCENES = {"october": "october", "april": "april", "october2014": "october"}
CHAIN = ["october", "april", "october2014"]


def run(cmd, log):
    with open(log, "ab") as out:
        subprocess.run(cmd, check=True, stdout=out, stderr=subprocess.STDOUT)


def registrations(summary_md):
    text = open(summary_md).read()
    m = re.search(r"registrations: (\d+) accepted, (\d+) rejected", text)
    return (int(m.group(1)), int(m.group(2))) if m else (0, 0)


OPTIONS = {"config": None, "map_config": None}


def laser_on(scenario, results):
    """The scenario with its nodding laser on (calm_day ships with it off), written beside the
    results; others as they are."""
    with open(scenario) as f:
        config = yaml.safe_load(f)
    if config["laser"]["enabled"]:
        return scenario
    config["laser"]["enabled"] = True
    path = os.path.join(results, "laser_on_" + os.path.basename(scenario))
    with open(path + ".tmp", "w") as f:
        yaml.safe_dump(config, f)
    os.replace(path + ".tmp", path)
    return path


def score_map(folder, scenes, positions_csv, yaml_name, out):
    """score_map of the folder's map against the scenes, positions_csv (registrations.csv or
    sweep_poses.csv) checked against its truth; returns the YAML figures."""
    yaml_path = os.path.join(folder, yaml_name)
    subprocess.run(["rosrun", "asv_headless", "score_map", "--map",
                    os.path.join(folder, "map.pcd"), "--sessions", ",".join(scenes),
                    "--registrations", os.path.join(folder, positions_csv),
                    "--truth", os.path.join(folder, "trajectories", "ground_truth.tum"),
                    "--yaml", yaml_path] +
                   (["--map-config", OPTIONS["map_config"]] if OPTIONS["map_config"] else []),
                   check=True, stdout=out)
    with open(yaml_path) as f:
        return yaml.safe_load(f)


def failed(error, folder):
    """The row of a run whose command failed."""
    return {"failed": "%s (see %s/log.txt)" % (os.path.basename(error.cmd[2]), folder)}


def session(folder, scenario, seed, name, previous_map, scenes_so_far):
    """Simulates, processes and scores one session; returns its row."""
    os.makedirs(folder, exist_ok=True)
    log = os.path.join(folder, "log.txt")
    bag = os.path.join(folder, "mission.bag")
    run(["rosrun", "asv_simulation", "simulate_mission", "--scenario", scenario,
         "--session", SCENES[name], "--start-epoch", EPOCHS[name], "--seed", str(seed),
         "--output", bag], log)
    cmd = ["rosrun", "asv_headless", "process_bag", "--input", bag, "--output", folder, "--quiet"]
    if previous_map:
        cmd += ["--previous-map", previous_map]
    if OPTIONS["config"]:
        cmd += ["--config", OPTIONS["config"]]
    run(cmd, log)
    # Both bags are reproducible from the seed; keep the folders small.
    os.remove(bag)
    if os.path.exists(os.path.join(folder, "output.bag")):
        os.remove(os.path.join(folder, "output.bag"))
    with open(os.path.join(folder, "score.md"), "wb") as out:
        score = score_map(folder, scenes_so_far, "registrations.csv", "score.yaml", out)
    if os.path.exists(os.path.join(folder, "sweep_poses.csv")):
        # The pose graph ran: the poses the map was built at, checked too.
        p = score_map(folder, scenes_so_far, "sweep_poses.csv", "score_sweep_poses.yaml",
                      subprocess.DEVNULL)
        score.update(poses_over_bound=p.get("registrations_over_bound", 0),
                     poses_checked=p.get("registrations_checked", 0),
                     pose_error_median_m=p.get("registration_error_median_m", 0.0))
    accepted, rejected = registrations(os.path.join(folder, "summary.md"))
    score.update(accepted=accepted, sweeps=accepted + rejected)
    return score


def single(results, scenario_dir, scenario, seed):
    folder = os.path.join(results, "%s_%d" % (scenario, seed))
    try:
        row = session(folder, laser_on(os.path.join(scenario_dir, scenario + ".yaml"), results),
                      seed, "october", None, ["october"])
    except subprocess.CalledProcessError as e:  # one failed run is a row, not the end of the table
        row = failed(e, folder)
    return [("%s seed %d" % (scenario, seed), row)]


def chain(results, scenario_dir, seeds):
    rows, previous, scenes = [], None, []
    tag = "chain_" + "_".join(str(s) for s in seeds)
    for name, seed in zip(CHAIN, seeds):
        folder = os.path.join(results, tag, name)
        scenes.append(SCENES[name])
        try:
            row = session(folder, os.path.join(scenario_dir, "windy_waves.yaml"), seed, name,
                          previous, list(scenes))
        except subprocess.CalledProcessError as e:  # the chain ends here, the table goes on
            rows.append(("%s %s (seed %d)" % (tag, name, seed), failed(e, folder)))
            break
        rows.append(("%s %s (seed %d)" % (tag, name, seed), row))
        previous = os.path.join(folder, "map.pcd")
    return rows


def pct(x):
    return "-" if x is None or x != x else "%.1f" % (100.0 * x)


def table(rows):
    lines = ["| run | registrations accepted / sweeps | over 1 m off | error median / max [m] | "
             "SA [%] | DA [%] | static unknown [%] | changed unknown [%] | no surface [%] | "
             "boathouse RMS [cm] | map offset [m] | graph poses over 1 m off / median [m] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in rows:
        if "failed" in r:
            lines.append("| %s | failed: %s |%s" % (name, r["failed"], " |" * 10))
            continue
        offset = r.get("map_offset_m", [0, 0, 0])
        graph = ("%d of %d / %.2f" % (r["poses_over_bound"], r["poses_checked"], r["pose_error_median_m"])
                 if "poses_checked" in r else "-")
        lines.append("| %s | %d / %d | %d | %.2f / %.2f | %s | %s | %s | %s | %s | %.1f | (%.2f, %.2f, %.2f) | %s |" % (
            name, r["accepted"], r["sweeps"], r.get("registrations_over_bound", 0),
            r.get("registration_error_median_m", 0.0), r.get("registration_error_max_m", 0.0),
            pct(r["static_accuracy"]), pct(r["dynamic_accuracy"]), pct(r["static_unknown_share"]),
            pct(r["changed_unknown_share"]), pct(r["no_surface_share"]),
            100.0 * r["boathouse_rms_m"] if r["boathouse_rms_m"] == r["boathouse_rms_m"] else float("nan"),
            offset[0], offset[1], offset[2], graph))
    return "\n".join(lines) + "\n"


def parse_run(text):
    """SCENARIO:SEED or chain:A-B-C as a job."""
    kind, _, value = text.partition(":")
    try:
        if kind == "chain":
            seeds = tuple(int(v) for v in value.split("-"))
            if len(seeds) != len(CHAIN):
                raise ValueError
            return ("chain", seeds)
        return ("single", kind, int(value))
    except ValueError:
        sys.exit("run_seeds: --runs takes SCENARIO:SEED or chain:A-B-C, got '%s'" % text)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--runs")
    parser.add_argument("--min-sa", type=float)
    parser.add_argument("--config")
    args = parser.parse_args()
    if args.config:
        OPTIONS["config"] = os.path.abspath(args.config)
        with open(args.config) as f:
            map_config = (yaml.safe_load(f).get("map") or {}).get("config") or ""
        if map_config:
            OPTIONS["map_config"] = os.path.abspath(map_config)  # as process_bag reads it
    scenario_dir = os.path.join(
        subprocess.check_output(["rospack", "find", "asv_simulation"], text=True).strip(),
        "config", "scenarios")
    results = os.path.abspath(args.results)
    os.makedirs(results, exist_ok=True)
    if args.runs:
        jobs = [parse_run(r) for r in args.runs.split(",")]
    elif args.quick:
        jobs = [("single", "windy_waves", s) for s in (1, 2)] + [("chain", (4, 5, 6))]
    else:
        jobs = ([("single", "windy_waves", s) for s in range(1, 11)] +
                [("single", "calm_day", s) for s in range(1, 6)] +
                [("chain", t) for t in ((4, 5, 6), (7, 8, 9), (11, 12, 13))])
    for j in jobs:
        if j[0] == "single" and not os.path.exists(os.path.join(scenario_dir, j[1] + ".yaml")):
            sys.exit("run_seeds: no scenario %s.yaml in %s" % (j[1], scenario_dir))
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(single, results, scenario_dir, j[1], j[2]) if j[0] == "single"
                   else pool.submit(chain, results, scenario_dir, j[1]) for j in jobs]
        rows = [row for f in futures for row in f.result()]
    text = table(rows)
    tmp = os.path.join(results, ".seeds.md.tmp")
    with open(tmp, "w") as out:
        out.write("# The shore map on many seeds (tools/run_seeds.py)\n\n" + text)
        out.flush()
        os.fsync(out.fileno())
    os.replace(tmp, os.path.join(results, "seeds.md"))
    sys.stdout.write(text)
    if args.min_sa is not None:
        low = [name for name, r in rows
               if "failed" in r or not 100.0 * r["static_accuracy"] >= args.min_sa]
        if low:
            sys.stderr.write("run_seeds: SA below %.1f %% (or failed): %s\n"
                             % (args.min_sa, ", ".join(low)))
            sys.exit(1)


if __name__ == "__main__":
    main()
