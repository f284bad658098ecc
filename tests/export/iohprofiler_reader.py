#!/usr/bin/env python3
"""Independent reader of an IOHprofiler export (issue 14, item 1).

Written from IOHexperimenter's analyzer format (a JSON index per function, with `version`,
`suite`, `function_id`, `function_name`, `maximization`, `algorithm {name, info}`, `attributes`
and `scenarios[{dimension, path, runs[{instance, evals, best{evals, y}}]}]`; the `.dat` file of a
scenario holds one block per run, each starting with the header `evaluations raw_y`) and from
docs/formats.md's mapping, not from the exporter's code. It compares the export with the results
folder's own files:

  iohprofiler_reader.py EXPORT_DIR RESULTS_DIR DIMENSION FUNCTION_IDS

FUNCTION_IDS is `name=id,name=id,...` as `mightysim fitness --list` orders the registry.
Prints one line per problem and exits 1 on the first mismatch.
"""
import csv
import json
import os
import sys


def fail(message):
    print(f"iohprofiler_reader: {message}", file=sys.stderr)
    sys.exit(1)


def expect(condition, message):
    if not condition:
        fail(message)


def version_tuple(text):
    return tuple(int(p) for p in text.split("."))


def read_dat(path):
    """Returns the runs of a .dat file: each a list of (evals, y)."""
    runs = []
    with open(path, encoding="ascii") as f:
        for number, line in enumerate(f, 1):
            expect(line.endswith("\n"), f"{path}:{number}: no line end")
            words = line.split()
            if words == ["evaluations", "raw_y"]:
                runs.append([])
                continue
            expect(runs, f"{path}:{number}: data before the first header")
            expect(len(words) == 2, f"{path}:{number}: {len(words)} fields, not 2")
            runs[-1].append((int(words[0]), float(words[1])))
    return runs


def main():
    export_dir, results_dir, dimension, ids_text = sys.argv[1:5]
    dimension = int(dimension)
    function_ids = {k: int(v) for k, v in (p.split("=") for p in ids_text.split(","))}
    with open(os.path.join(results_dir, "manifest.json")) as f:
        manifest = json.load(f)
    conditions = manifest["conditions"]
    expect(sorted(os.listdir(export_dir)) == sorted(c["name"] for c in conditions),
           f"folders {sorted(os.listdir(export_dir))} are not the conditions")
    runs_checked = 0
    for condition in conditions:
        name = condition["name"]
        config = condition["config"]
        function = config["fitness.function"]
        fid = function_ids[function]
        particles = int(config["pso.particles"])
        generations = int(config["pso.generations"])
        folder = os.path.join(export_dir, name)
        index_name = f"IOHprofiler_f{fid}_{function}.json"
        expect(sorted(os.listdir(folder)) == sorted([index_name, f"data_f{fid}_{function}"]),
               f"{folder}: holds {sorted(os.listdir(folder))}")
        with open(os.path.join(folder, index_name)) as f:
            index = json.load(f)
        expect(version_tuple(index["version"]) >= (0, 3, 3), f"version {index['version']}")
        expect(isinstance(index["suite"], str) and index["suite"], "suite")
        expect(index["function_id"] == fid, f"function_id {index['function_id']} != {fid}")
        expect(index["function_name"] == function, "function_name")
        expect(index["maximization"] is True, "maximization must be true")
        expect(index["algorithm"]["name"] == name, "algorithm.name is the condition")
        expect(isinstance(index["algorithm"]["info"], str), "algorithm.info")
        expect(index["attributes"] == ["evaluations", "raw_y"], "attributes")
        expect(len(index["scenarios"]) == 1, "one scenario per condition")
        scenario = index["scenarios"][0]
        expect(scenario["dimension"] == dimension, f"dimension {scenario['dimension']}")
        expect(scenario["path"] == f"data_f{fid}_{function}/IOHprofiler_f{fid}_DIM{dimension}.dat",
               f"path {scenario['path']}")
        dat_runs = read_dat(os.path.join(folder, scenario["path"]))
        trials = sorted((t["run"], t["seed"]) for t in manifest["trials"] if t["condition"] == name)
        expect(len(scenario["runs"]) == len(trials) == len(dat_runs),
               f"{name}: {len(scenario['runs'])} runs, {len(dat_runs)} blocks, {len(trials)} trials")
        for run, dat, (k, seed) in zip(scenario["runs"], dat_runs, trials):
            trial_dir = os.path.join(results_dir, "trials", name, f"run{k}")
            with open(os.path.join(trial_dir, "summary.json")) as f:
                summary = json.load(f)
            with open(os.path.join(trial_dir, "generations.csv")) as f:
                gbest = [float(r["gbest_fitness"]) for r in csv.DictReader(f)]
            expect(len(gbest) == generations + 1, f"{trial_dir}: {len(gbest)} generations")
            expect(run["instance"] == 1, "instance")
            expect(run["run"] == k and run["seed"] == seed == summary["seed"], f"{name} run {k}: seed")
            # Every generation evaluates the whole swarm; generation 0 is the initial swarm.
            expect(run["evals"] == (summary["generations"] + 1) * particles,
                   f"{name} run {k}: evals {run['evals']}")
            expect(run["best"]["y"] == summary["fitness"], f"{name} run {k}: best y")
            first_best = next(g for g, y in enumerate(gbest) if y == summary["fitness"])
            expect(run["best"]["evals"] == (first_best + 1) * particles,
                   f"{name} run {k}: best evals {run['best']['evals']}")
            # The .dat block: generation 0, every improvement, and the last evaluation.
            lines = [((0 + 1) * particles, gbest[0])]
            for g in range(1, len(gbest)):
                if gbest[g] > lines[-1][1] or g == len(gbest) - 1:
                    lines.append(((g + 1) * particles, max(gbest[g], lines[-1][1])))
            expect(dat == lines, f"{name} run {k}: .dat block {dat[:3]}... != {lines[:3]}...")
            runs_checked += 1
        print(f"{name}: f{fid} {function}, {len(dat_runs)} runs agree with the results folder")
    print(f"iohprofiler_reader: {len(conditions)} conditions, {runs_checked} runs checked")


if __name__ == "__main__":
    main()
