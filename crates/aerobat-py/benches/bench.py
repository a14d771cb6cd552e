"""Speed of aerobat from Python (docs/performance.md, "Python"):

    python crates/aerobat-py/benches/bench.py

- one ``Controller.evaluate`` call of the dynamic feedback (state as a float64 array, a Sample);
- ``evaluate_batch`` throughput over 100 000 lanes on the rayon pool (RAYON_NUM_THREADS, default
  one thread per core): the median of nine rounds, each the best of three repeats (the target is
  met when the median meets it; ``batch_ab.py`` compares two builds in one process);
- the adapter's share of a RotorPy step: RotorPy's Environment flying a Crazyflie circle with the
  aerodynamic Multirotor, the time inside ``MovingFrameController.update`` over the whole run,
  and RotorPy's ``SE3Control.update`` for scale.

Each figure is the best of several repeats (timeit's advice: the minimum is the least disturbed).
"""

import os
import statistics
import time
import timeit

import numpy as np

import aerobat


def best_per_call(fn, number, repeat=7):
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def bench_evaluate():
    vehicle = aerobat.Vehicle.reference()
    reference = aerobat.Reference(aerobat.Trajectory.paper())
    sample = reference.sample(3.0)
    x = aerobat.state(sample.position + 0.05, sample.velocity, sample.world_from_reference, sample.omega_derivatives[0])
    controller = aerobat.Controller(vehicle, "dynamic")
    controller.evaluate(3.0, x, sample)
    per_call = best_per_call(lambda: controller.evaluate(3.0, x, sample), number=20000)
    with_read = best_per_call(
        lambda: (lambda c: (c.thrust, c.torque_body))(controller.evaluate(3.0, x, sample)), number=20000
    )
    return per_call, with_read


def batch_inputs(package, n):
    """A prepared ``evaluate_batch`` call of ``package`` (an aerobat build): n lanes along the paper's trajectory, 0.1 m off in position."""
    vehicle = package.Vehicle.reference()
    reference = package.Reference(package.Trajectory.paper())
    times = np.linspace(0.5, 14.5, n)
    samples = reference.sample(times)
    rng = np.random.default_rng(1)
    states = np.empty((n, 18))
    states[:, 0:3] = samples.position + rng.normal(scale=0.1, size=(n, 3))
    states[:, 3:6] = samples.velocity
    states[:, 6:15] = samples.world_from_reference.reshape(n, 9)
    states[:, 15:18] = samples.omega_derivatives[:, 0, :]
    controller = package.Controller(vehicle, "dynamic")
    controller.evaluate_batch(times, states, samples)
    return lambda: controller.evaluate_batch(times, states, samples)


def batch_rate(run, n, rounds=9):
    """evaluations/s of `run` over n lanes: each round's best of three repeats, all rounds."""
    return [n / best_per_call(run, number=3, repeat=3) for _ in range(rounds)]


def bench_batch(n=100_000):
    return batch_rate(batch_inputs(aerobat, n), n)


def bench_rotorpy():
    try:
        from rotorpy.controllers.quadrotor_control import SE3Control
        from rotorpy.environments import Environment
        from rotorpy.trajectories.circular_traj import ThreeDCircularTraj
        from rotorpy.vehicles.crazyflie_params import quad_params
        from rotorpy.vehicles.multirotor import Multirotor
    except ImportError:
        return None
    from aerobat.rotorpy import MovingFrameController

    class Timed:
        def __init__(self, inner):
            self.inner, self.seconds, self.calls = inner, 0.0, 0

        def update(self, t, state, flat):
            start = time.perf_counter()
            out = self.inner.update(t, state, flat)
            self.seconds += time.perf_counter() - start
            self.calls += 1
            return out

    def run(controller, t_final=5.0):
        trajectory = ThreeDCircularTraj(center=np.array([0, 0, 1.0]), radius=np.array([1.0, 1.0, 0.0]), yaw_bool=True)
        flat = trajectory.update(0.0)
        initial = {"x": flat["x"], "v": flat["x_dot"], "q": np.array([0, 0, 0, 1.0]), "w": np.zeros(3),
                   "wind": np.zeros(3),
                   "rotor_speeds": np.full(4, np.sqrt(quad_params["mass"] * 9.81 / (4 * quad_params["k_eta"])))}
        vehicle = Multirotor(quad_params, initial_state=initial, control_abstraction="cmd_motor_speeds", aero=True)
        timed = Timed(controller)
        env = Environment(vehicle=vehicle, controller=timed, trajectory=trajectory, sim_rate=100)
        start = time.perf_counter()
        env.run(t_final=t_final, terminate=False, plot=False, animate_bool=False, verbose=False)
        total = time.perf_counter() - start
        return timed.seconds / timed.calls, total / timed.calls, timed.seconds / total

    ours = min((run(MovingFrameController(quad_params)) for _ in range(3)), key=lambda r: r[2])
    theirs = min((run(SE3Control(quad_params)) for _ in range(3)), key=lambda r: r[2])
    return ours, theirs


def main():
    threads = os.environ.get("RAYON_NUM_THREADS", f"{os.cpu_count()} (one per core)")
    per_call, with_read = bench_evaluate()
    print(f"evaluate (dynamic, 18-entry state): {per_call * 1e6:.2f} µs per call, "
          f"{with_read * 1e6:.2f} µs reading thrust and torque")
    rates = bench_batch()
    print(f"evaluate_batch (dynamic, 100000 lanes, rayon threads {threads}): median {statistics.median(rates) / 1e6:.2f} "
          f"M evaluations/s (rounds {min(rates) / 1e6:.2f} .. {max(rates) / 1e6:.2f})")
    rotorpy = bench_rotorpy()
    if rotorpy is None:
        print("rotorpy not installed: adapter share skipped")
        return
    (ours_update, ours_step, ours_share), (se3_update, se3_step, se3_share) = rotorpy
    print(f"RotorPy step with the adapter: {ours_step * 1e6:.0f} µs, of which "
          f"MovingFrameController.update {ours_update * 1e6:.1f} µs ({100 * ours_share:.1f} %)")
    print(f"RotorPy step with SE3Control: {se3_step * 1e6:.0f} µs, of which "
          f"SE3Control.update {se3_update * 1e6:.1f} µs ({100 * se3_share:.1f} %)")


if __name__ == "__main__":
    main()
