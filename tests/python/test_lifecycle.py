"""Reset, many instances, threads, and loading the library again and again."""
import os
import threading

from conftest import Unit, runnable

SCENE = "falling_blob"
NAMES = ["fluid2.centroid_y", "fluid2.velocity_y", "kinetic_energy", "max_speed",
         "solver.steps", "solver.ppe_iterations"]


def run(unit: Unit, steps: int = 6, h: float = 0.02, values=None) -> list:
    unit.start({**runnable(SCENE), **(values or {})}, stop=1.0)
    return unit.record([h] * steps, NAMES)


def test_reset_ten_times_gives_bit_identical_runs():
    unit = Unit(SCENE)
    first = run(unit)
    for _ in range(10):
        unit.fmu.reset()
        assert run(unit) == first
    # Reset also undoes parameters: a changed run, then reset, then the start values.
    unit.fmu.reset()
    changed = run(unit, values={"fluid2.density": 3.0})
    assert changed != first
    unit.fmu.reset()
    unit.start({"numerics.particle_spacing": 0.05}, stop=1.0)
    assert unit.get(["fluid2.density"])[0] == 2.0
    unit.free(unload=False)


def run_alone(name: str, steps: int = 6, values=None) -> list:
    unit = Unit(SCENE, name)
    record = run(unit, steps=steps, values=values)
    unit.free(unload=False)
    return record


def test_two_instances_interleaved_match_each_alone():
    alone_a = run_alone("alone-a")
    alone_b = run_alone("alone-b", values={"fluid2.density": 3.0})
    a, b = Unit(SCENE, "a"), Unit(SCENE, "b")
    a.start(runnable(SCENE), stop=1.0)
    b.start({**runnable(SCENE), "fluid2.density": 3.0}, stop=1.0)
    got_a, got_b = [], []
    for _ in range(6):
        a.step(0.02)
        b.step(0.02)
        got_a.append(a.get(NAMES))
        got_b.append(b.get(NAMES))
    assert got_a == alone_a and got_b == alone_b
    a.free(unload=False)
    b.free(unload=False)


def test_two_instances_on_two_threads_match_each_alone():
    alone = run_alone("alone", steps=10)
    results = {}

    def work(name):
        unit = Unit(SCENE, name)
        results[name] = run(unit, steps=10)
        unit.free(unload=False)

    threads = [threading.Thread(target=work, args=(f"thread-{k}",)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results["thread-0"] == alone and results["thread-1"] == alone


def resident_kib() -> int:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))


def worker_threads() -> int:
    """Threads of this process that belong to an mpldd instance's pool."""
    count = 0
    for task in os.listdir("/proc/self/task"):
        try:
            with open(f"/proc/self/task/{task}/comm") as f:
                count += f.read().startswith("mpldd-")
        except OSError:
            pass  # the thread ended meanwhile
    return count


def test_a_hundred_load_run_free_unload_cycles():
    assert worker_threads() == 0
    memory = []
    for cycle in range(100):
        unit = Unit(SCENE, f"cycle-{cycle}")
        unit.start({**runnable(SCENE), "numerics.threads": 2}, stop=1.0)
        unit.step(0.01)
        assert worker_threads() == 2  # the instance's own pool
        unit.free(unload=True)
        if cycle in (19, 99):
            memory.append(resident_kib())
    # Every worker thread was joined when its instance was freed.
    assert worker_threads() == 0
    growth_mib = (memory[1] - memory[0]) / 1024
    assert growth_mib < 16, f"resident memory grew {growth_mib:.1f} MiB over 80 cycles"
