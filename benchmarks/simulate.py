"""Single-track simulation speed: real-time factor and yaw-rate error against the adaptive reference.

Manoeuvres (10 s, bundled sedan on linear and on MF 6.1 tires): a sine steer at 20 m/s (0.5 Hz, 2 deg road
wheel) and an open-loop double lane change (a full sine period of steer and then its negative). For each fixed
step it prints the real-time factor (simulated / wall time) and the maximum yaw-rate error as a fraction of
its peak, against ``method="reference"`` (DOP853, rtol 1e-10). With CommonRoad's vehicle models installed
(``pip install commonroad-vehicle-models``) it also times their single-track and multibody models integrated
by scipy on the same sine input, as a side-by-side ratio. Targets from issue 4: 3000x real time on one core
for the single track with MF 6.1 tires at a yaw-rate error below 0.5 % of peak; 50x faster than CommonRoad's
multibody model.

    python benchmarks/simulate.py
"""

import math
import time

import numpy as np

import vdyn
import vdyn.params

DURATION = 10.0
TARGET_REAL_TIME = 3000.0


def sine(t):
    return math.radians(2.0) * np.sin(2 * np.pi * 0.5 * t)


def lane_change(t):
    """Open-loop double lane change: one full sine period of steer, then its negative (over and back)."""
    wave = math.radians(2.0) * np.sin(2 * np.pi * 0.4 * (t - 1.0))
    return np.where((t >= 1.0) & (t < 3.5), wave, np.where((t >= 3.5) & (t < 6.0), -wave, 0.0))


def timed(function, repeats=3):
    function()
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        value = function()
        best = min(best, time.perf_counter() - start)
    return best, value


def vdyn_table():
    print(f"{'vehicle':<10} {'manoeuvre':<12} {'dt [ms]':>8} {'real time x':>12} {'yaw error / peak':>18}")
    best_mf = 0.0
    for vehicle, label in (("sedan", "linear"), ("sedan_mf", "MF 6.1")):
        for name, steer, speed in (("sine", sine, 20.0), ("lane change", lane_change, 20.0)):
            reference = vdyn.simulate(vehicle, speed=speed, steer=steer, duration=DURATION, dt=1e-3, method="reference")
            peak = np.max(np.abs(reference["yaw_rate"]))
            for dt in (1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2):
                wall, result = timed(
                    lambda dt=dt, vehicle=vehicle, speed=speed, steer=steer: vdyn.simulate(
                        vehicle, speed=speed, steer=steer, duration=DURATION, dt=dt
                    )
                )
                exact = np.interp(result.time, reference.time, reference["yaw_rate"])
                error = np.max(np.abs(result["yaw_rate"] - exact)) / peak
                factor = DURATION / wall
                if label == "MF 6.1" and error < 0.005:
                    best_mf = max(best_mf, factor)
                print(f"{label:<10} {name:<12} {dt * 1e3:8.1f} {factor:12.0f} {error:18.2e}")
    print(
        f"best MF 6.1 real-time factor within 0.5 % yaw error: {best_mf:.0f}x "
        f"({best_mf / TARGET_REAL_TIME:.2f}x the 3000x target)"
    )
    return best_mf


def commonroad_side_by_side(ours_factor):
    try:
        from scipy.integrate import solve_ivp
        from vehiclemodels.init_mb import init_mb
        from vehiclemodels.parameters_vehicle2 import parameters_vehicle2
        from vehiclemodels.vehicle_dynamics_mb import vehicle_dynamics_mb
        from vehiclemodels.vehicle_dynamics_st import vehicle_dynamics_st
    except ImportError:
        print("CommonRoad vehicle models not installed: side-by-side skipped")
        return
    p = parameters_vehicle2()
    omega = 2 * np.pi * 0.5
    amplitude = math.radians(2.0)

    def steering_rate(t):
        return amplitude * omega * math.cos(omega * t)

    st = lambda t, x: vehicle_dynamics_st(x, [steering_rate(t), 0.0], p)  # noqa: E731
    wall_st, _ = timed(lambda: solve_ivp(st, (0, DURATION), [0, 0, 0, 20.0, 0, 0, 0], rtol=1e-6, atol=1e-8), 1)
    x0 = init_mb([0, 0, 0, 20.0, 0, 0, 0], p)
    mb = lambda t, x: vehicle_dynamics_mb(x, [steering_rate(t), 0.0], p)  # noqa: E731
    wall_mb, _ = timed(lambda: solve_ivp(mb, (0, DURATION), x0, method="LSODA", rtol=1e-6, atol=1e-8), 1)
    print(
        f"CommonRoad single-track with scipy: {DURATION / wall_st:8.1f}x real time "
        f"(vdyn MF single track {ours_factor / (DURATION / wall_st):.0f}x faster)"
    )
    print(
        f"CommonRoad multibody with scipy:    {DURATION / wall_mb:8.1f}x real time "
        f"(vdyn MF single track {ours_factor / (DURATION / wall_mb):.0f}x faster; target 50x)"
    )


def batch_throughput(variants=1000):
    """Runs per second of a batch of variants on one core and on all cores (target: 1.8x on 2 cores)."""
    import copy

    import numba

    from vdyn.params import load_vehicle
    from vdyn.sim import simulate_batch

    base = load_vehicle("sedan_mf").model_dump(exclude_none=True)
    rng = np.random.default_rng(0)
    vehicles = []
    for _ in range(variants):
        data = copy.deepcopy(base)
        data["units"][0]["mass"] *= rng.uniform(0.85, 1.15)
        data["units"][0]["yaw_inertia"] *= rng.uniform(0.85, 1.15)
        vehicles.append(vdyn.params.vehicle_from_dict(data))
    speeds = rng.uniform(15.0, 30.0, variants)
    rates = {}
    for threads in (1, numba.config.NUMBA_NUM_THREADS):
        numba.set_num_threads(threads)
        wall, _ = timed(lambda: simulate_batch(vehicles, speed=speeds, steer=sine, duration=DURATION, dt=1e-2), 1)
        rates[threads] = variants / wall
        print(f"batch of {variants} MF 6.1 variants, 10 s at 10 ms, {threads} thread(s): {rates[threads]:7.1f} runs/s")
    cores = max(rates)
    print(f"speed-up on {cores} cores: {rates[cores] / rates[1]:.2f}x (target 1.8x on 2 cores)")


if __name__ == "__main__":
    import warnings

    warnings.simplefilter("ignore")
    start = time.perf_counter()
    vdyn.simulate("sedan_mf", duration=0.01)
    print(f"first call (compile or cache load) and tire loading: {time.perf_counter() - start:.2f} s")
    commonroad_side_by_side(vdyn_table())
    batch_throughput()
