"""holotrack as other projects use it, against an installed tree (tests/package/CMakeLists.txt runs each mode).

  install     cmake --install the build tree into PREFIX (fresh), and check the CMake package files are there
  downstream  configure and build examples/cpp against PREFIX alone, run it on a scenario, and compare its own
              loop's outcome with `holotrack run --plant ideal` of the same scenario (the same law on the same
              perfect plant: equal to rounding)
  headers     compile every installed public header on its own (tests/package/headers)
  venv        pip install the checkout into a fresh virtual environment and run the Python suite there, from a
              folder outside the checkout
  catkin      this repository under a fresh catkin workspace's src/, built by catkin_make; then
              ros/launch/holotrack_ros.launch with plant:=true runs the controller against the simulated arm
              for 2 s on a private master, and its log must show every period solved and the tip on the path
"""
import argparse
import json
import os
import pathlib
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time


def run(command, **kwargs):
    print("+", " ".join(str(c) for c in command), flush=True)
    return subprocess.run([str(c) for c in command], check=True, text=True, **kwargs)


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    path.mkdir(parents=True)
    return path


def configure_against_prefix(args, source, build):
    # Only PREFIX is searched for holotrack: the build tree's own package registry is off, and so is the
    # user registry, so a stale tree cannot stand in for the installed one.
    run([args.cmake, "-S", source, "-B", fresh(build), f"-DCMAKE_PREFIX_PATH={args.prefix}",
         "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF", "-DCMAKE_BUILD_TYPE=Release"])
    cache = (build / "CMakeCache.txt").read_text()
    found = re.search(r"^holotrack_DIR:PATH=(.*)$", cache, re.M).group(1)
    expected = args.prefix / "lib" / "cmake" / "holotrack"
    assert pathlib.Path(found).resolve() == expected.resolve(), f"holotrack found at {found}, not in {expected}"
    run([args.cmake, "--build", build, "-j2"])


def install(args):
    fresh(args.prefix)
    run([args.cmake, "--install", args.build, "--prefix", args.prefix])
    package = args.prefix / "lib" / "cmake" / "holotrack"
    for name in ("holotrackConfig.cmake", "holotrackConfigVersion.cmake", "holotrackTargets.cmake"):
        assert (package / name).is_file(), f"missing {package / name}"
    assert (args.prefix / "include" / "holotrack" / "version.hpp").is_file()


def parse_example_line(line):
    label, *fields = line.split()
    values = dict(field.split("=", 1) for field in fields)
    return label, values


def downstream(args):
    build = args.work / "example"
    configure_against_prefix(args, args.source / "examples" / "cpp", build)
    scenario = args.source / "examples" / "thesis" / "scleronomic_experiment.yaml"
    example = run([build / "track_scenario", scenario], capture_output=True).stdout
    with tempfile.TemporaryDirectory() as folder:
        out = pathlib.Path(folder) / "out"
        run([args.cli, "run", scenario, "--plant", "ideal", "--out", out, "--no-report"], capture_output=True)
        summary = json.loads((out / "summary.json").read_text())
    print(example)
    lines = example.strip().splitlines()
    assert lines[0].startswith("holotrack "), lines[0]
    results = dict(parse_example_line(line) for line in lines[1:])
    methods = {m["label"]: m for m in summary["methods"]}
    assert set(results) == set(methods), (sorted(results), sorted(methods))
    for label, values in results.items():
        metrics = methods[label]
        assert int(values["steps"]) == metrics["rows"], (label, values["steps"], metrics["rows"])
        for status, count in metrics["status_counts"].items():
            assert int(values[status]) == count, (label, status, values, metrics["status_counts"])
        # The same commands applied to the same plant: the two loops differ only in rounding (1e-12 m on errors
        # of 1e-4..1e-2 m; the error is a difference of positions of ~1 m, each good to ~1e-15 m per step).
        assert abs(float(values["max_abs_error_m"]) - metrics["max_abs_error_m"]) <= 1e-12, (label, values, metrics)
        assert abs(float(values["max_abs_command_radps"]) - metrics["max_abs_command_radps"]) <= 1e-12, label


def headers(args):
    configure_against_prefix(args, args.source / "tests" / "package" / "headers", args.work / "headers")


def venv(args):
    # In the system's temporary folder, outside the checkout and its build tree, as a user's environment would be.
    with tempfile.TemporaryDirectory(prefix="holotrack_venv_") as folder:
        venv_in(args, pathlib.Path(folder))


def venv_in(args, work):
    env = work / "venv"
    # Debian's python3 with its packages (numpy, pytest, setuptools, pybind11) seen from the venv; pip and the
    # build run without network (--no-build-isolation: the build backend is the venv's own setuptools).
    run([args.python, "-m", "venv", "--system-site-packages", env])
    python = env / "bin" / "python"
    environment = dict(os.environ)
    environment.pop("PYTHONPATH", None)
    # Reuse the suite's compiled tree for the extension (python/setup_cmake.py); a new checkout builds its own.
    environment["HOLOTRACK_CMAKE_BUILD_DIR"] = str(args.build)
    run([python, "-m", "pip", "install", "--no-build-isolation", "--no-deps", "--no-index", args.source],
        env=environment)
    outside = work / "outside"
    outside.mkdir()
    environment["HOLOTRACK_SOURCE_DIR"] = str(args.source)
    environment["HOLOTRACK_CLI"] = str(args.cli)
    located = run([python, "-c", "import holotrack, sys; print(holotrack.__file__); print(holotrack.__version__)"],
                  cwd=outside, env=environment, capture_output=True).stdout.split()
    assert pathlib.Path(located[0]).resolve().is_relative_to(env.resolve()), f"imported {located[0]}, not the venv's"
    version = (args.source / "VERSION").read_text().strip()
    assert located[1] == version, (located[1], version)
    run([python, "-m", "pytest", "-q", "-p", "no:cacheprovider", args.source / "tests" / "python"],
        cwd=outside, env=environment)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def catkin(args):
    # Outside the checkout: under it, the workspace's link back to the checkout would make a loop that ROS's
    # package search follows (the same package found at every depth).
    workspace = pathlib.Path(tempfile.mkdtemp(prefix="holotrack_catkin_ws_"))
    try:
        catkin_workspace(args, workspace)
    finally:
        shutil.rmtree(workspace, ignore_errors=True)


def catkin_workspace(args, workspace):
    (workspace / "src").mkdir()
    (workspace / "src" / "holotrack").symlink_to(args.source, target_is_directory=True)
    # Build type None: no optimisation flags, the quickest build of what a workspace would build. catkin's own
    # scripts need Debian's python3 (catkin_pkg), which a python3 earlier on PATH may not be.
    run(["catkin_make", "-C", workspace, "-j2", "-DCMAKE_BUILD_TYPE=None", f"-DPYTHON_EXECUTABLE={args.python}"],
        stdin=subprocess.DEVNULL)
    devel = workspace / "devel"
    for node in ("holotrack_ros", "holotrack_ros_plant", "holotrack"):
        assert os.access(devel / "lib" / "holotrack" / node, os.X_OK), f"no {node} in {devel / 'lib' / 'holotrack'}"
    version = run([devel / "lib" / "holotrack" / "holotrack", "--version"], capture_output=True).stdout.strip()
    assert version == "holotrack " + (args.source / "VERSION").read_text().strip(), version

    port = free_port()
    logs = fresh(args.work / "catkin_ros_logs")
    environment = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1",
                       ROS_HOME=str(logs), ROS_LOG_DIR=str(logs))
    setup = devel / "setup.bash"
    log = logs / "holotrack_ros.csv"
    master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=environment,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(1.5)
        launch = (f"source {setup} && roslaunch holotrack holotrack_ros.launch plant:=true duration_s:=2 "
                  f"method:=kc_kb500_kr5 log:={log}")
        run(["bash", "-c", launch], env=environment, stdin=subprocess.DEVNULL, timeout=120)
    finally:
        master.terminate()
        master.wait(timeout=30)
    rows = log.read_text().strip().splitlines()
    header = rows[0].split(",")
    values = [dict(zip(header, row.split(","))) for row in rows[1:]]
    # 2 s at T = 50 ms: 40 periods, give or take the last one.
    assert 38 <= len(values) <= 42, len(values)
    assert all(v["status"] == "solved" and v["watchdog_stop"] == "0" for v in values), rows[:5]
    # KC with k_b = 500 tracks the thesis path to 0.04 mm on the ideal plant; on the scenario's kinematic plant
    # (10 ms latency, 14-bit encoders) over ROS within a few tenths of a millimetre (docs/ros.md).
    worst = max(max(abs(float(v[k])) for k in ("e_x_m", "e_y_m", "e_z_m")) for v in values)
    assert worst < 2e-3, worst


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("mode", choices=["install", "downstream", "headers", "venv", "catkin"])
    parser.add_argument("--source", type=pathlib.Path, required=True)
    parser.add_argument("--build", type=pathlib.Path, required=True)
    parser.add_argument("--work", type=pathlib.Path, required=True)
    parser.add_argument("--cmake", default="cmake")
    parser.add_argument("--cli")
    parser.add_argument("--python", default=sys.executable)
    args = parser.parse_args()
    args.prefix = args.work / "prefix"
    {"install": install, "downstream": downstream, "headers": headers, "venv": venv, "catkin": catkin}[args.mode](args)


if __name__ == "__main__":
    main()
