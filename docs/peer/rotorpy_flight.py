"""The peer side of aerobat's performance comparison (docs/performance.md).

Flies RotorPy's SE3Control with its Multirotor simulator (Crazyflie parameters, the default
scipy solve_ivp integration, the default IMU/motion-capture/estimator pipeline of
rotorpy.environments.Environment) along ThreeDCircularTraj (radius 1 m at 0.2 Hz about
(0, 0, 1) m, yaw 0) for 10 s, from rest at the circle's first point, and writes the results to
CSV with Environment.save_to_csv: the same flight aerobat's `sim/flight_10s_csv/dynamic`
benchmark simulates and writes. Timed with time.perf_counter, imports excluded, best of
--repeats runs (wall time; the CPU time of the process is recorded beside it), at 1 kHz (aerobat's rate) and at RotorPy's default 100 Hz; plus the median and
best time of one SE3Control.update call along the trajectory. Prints and writes a flat JSON
object (seconds).
"""

import argparse
import json
import os
import platform
import statistics
import sys
import time

t_import = time.perf_counter()
import numpy as np  # noqa: E402
import scipy  # noqa: E402
import rotorpy  # noqa: E402,F401
from importlib.metadata import version  # noqa: E402
from rotorpy.controllers.quadrotor_control import SE3Control  # noqa: E402
from rotorpy.environments import Environment  # noqa: E402
from rotorpy.trajectories.circular_traj import ThreeDCircularTraj  # noqa: E402
from rotorpy.vehicles.crazyflie_params import quad_params  # noqa: E402
from rotorpy.vehicles.multirotor import Multirotor  # noqa: E402

import_s = time.perf_counter() - t_import

DURATION = 10.0


def initial_state():
    return {
        "x": np.array([1.0, 0.0, 1.0]),
        "v": np.zeros(3),
        "q": np.array([0.0, 0.0, 0.0, 1.0]),  # [i, j, k, w]
        "w": np.zeros(3),
        "wind": np.zeros(3),
        "rotor_speeds": np.array([1788.53, 1788.53, 1788.53, 1788.53]),
    }


def trajectory():
    return ThreeDCircularTraj(
        center=np.array([0.0, 0.0, 1.0]),
        radius=np.array([1.0, 1.0, 0.0]),
        freq=np.array([0.2, 0.2, 0.0]),
    )


def flight(rate_hz, csv_path):
    """One end-to-end flight: total, simulation and CSV wall times (s), exit status, rows and
    the total CPU time of this process (s)."""
    c0 = time.process_time()
    t0 = time.perf_counter()
    env = Environment(
        vehicle=Multirotor(quad_params, initial_state=initial_state()),
        controller=SE3Control(quad_params),
        trajectory=trajectory(),
        sim_rate=rate_hz,
    )
    t1 = time.perf_counter()
    result = env.run(t_final=DURATION, use_mocap=False, terminate=False, plot=False,
                     animate_bool=False, verbose=False)
    t2 = time.perf_counter()
    env.save_to_csv(csv_path)
    t3 = time.perf_counter()
    cpu = time.process_time() - c0
    rows = len(result["time"])
    return t3 - t0, t2 - t1, t3 - t2, result["exit"].name, rows, cpu


def controller_update(samples):
    """Median and best wall time of one SE3Control.update on states along the circle."""
    controller = SE3Control(quad_params)
    traj = trajectory()
    rng = np.random.default_rng(5)
    cases = []
    for _ in range(samples):
        t = rng.uniform(0.0, DURATION)
        flat = traj.update(t)
        state = initial_state()
        state["x"] = flat["x"] + rng.uniform(-0.3, 0.3, 3)
        state["v"] = flat["x_dot"] + rng.uniform(-0.3, 0.3, 3)
        q = rng.normal(size=4) * np.array([0.1, 0.1, 0.1, 0.0]) + np.array([0.0, 0.0, 0.0, 1.0])
        state["q"] = q / np.linalg.norm(q)
        state["w"] = rng.uniform(-0.5, 0.5, 3)
        cases.append((t, state, flat))
    times = []
    for t, state, flat in cases:
        s = time.perf_counter()
        controller.update(t, state, flat)
        times.append(time.perf_counter() - s)
    return statistics.median(times), min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="JSON output path")
    parser.add_argument("--csv-dir", required=True, help="where the flights' CSV files go")
    parser.add_argument("--repeats", type=int, default=2, help="runs per rate (best is kept)")
    args = parser.parse_args()
    os.makedirs(args.csv_dir, exist_ok=True)

    out = {
        "rotorpy": version("rotorpy"),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "machine": platform.processor() or platform.machine(),
        "repeats": args.repeats,
        "import_s": import_s,
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "load_average_before": os.getloadavg()[0],
    }
    for rate, key in [(1000, "1khz"), (100, "100hz")]:
        best = None
        for i in range(args.repeats):
            csv_path = os.path.join(args.csv_dir, f"rotorpy_{key}.csv")
            run = flight(rate, csv_path)
            print(f"rotorpy {rate} Hz run {i + 1}/{args.repeats}: total {run[0]:.3f} s "
                  f"(simulation {run[1]:.3f} s, csv {run[2]:.3f} s, CPU {run[5]:.3f} s), "
                  f"{run[4]} rows, exit {run[3]}",
                  file=sys.stderr)
            if best is None or run[0] < best[0]:
                best = run
        out[f"rotorpy_{key}_total_s"] = best[0]
        out[f"rotorpy_{key}_sim_s"] = best[1]
        out[f"rotorpy_{key}_csv_s"] = best[2]
        out[f"rotorpy_{key}_cpu_s"] = best[5]
        out[f"rotorpy_{key}_rows"] = best[4]
        out[f"rotorpy_{key}_exit"] = best[3]
    out["load_average_after"] = os.getloadavg()[0]
    median, best = controller_update(2000)
    out["rotorpy_update_median_s"] = median
    out["rotorpy_update_best_s"] = best

    text = json.dumps(out, indent=1)
    with open(args.out, "w") as f:
        f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
