"""REBOUND's tree code and direct summation on this machine, for same-run ratios (scripts/peers).

Plummer sphere (scale 1, clipped at 10), G = 1, softening 1e-3, leapfrog; the tree at opening
angle 0.5 (REBOUND's criterion: cell width / distance to the particle < θ)."""
import math, random, sys, time
import rebound

def plummer(sim, n, seed):
    rnd = random.Random(seed)
    for _ in range(n):
        r = 1.0 / math.sqrt(rnd.random() ** (-2.0 / 3.0) - 1.0)
        r = min(r, 10.0)
        u, ph = 2 * rnd.random() - 1, 2 * math.pi * rnd.random()
        s = math.sqrt(1 - u * u)
        sim.add(m=1.0 / n, x=r * s * math.cos(ph), y=r * s * math.sin(ph), z=r * u,
                vx=0.01 * rnd.gauss(0, 1), vy=0.01 * rnd.gauss(0, 1), vz=0.01 * rnd.gauss(0, 1))

def run(gravity, n, steps):
    sim = rebound.Simulation()
    sim.G = 1.0
    sim.integrator = "leapfrog"
    sim.dt = 1e-4
    sim.softening = 1e-3
    sim.gravity = gravity
    if gravity == "tree":
        sim.opening_angle2 = 0.25
        sim.boundary = "open"
        sim.root_size = 25.0
        sim.N_root_x = sim.N_root_y = sim.N_root_z = 1
    plummer(sim, n, 5)
    sim.steps(1)
    t = time.perf_counter()
    sim.steps(steps)
    return (time.perf_counter() - t) / steps

tree = run("tree", 50_000, 3)
print(f"REBOUND {rebound.__version__} tree, N = 50000, theta = 0.5, 1 thread: {50_000 / tree:.3e} particle-steps/s")
n = 16_384
basic = run("basic", n, 1)
print(f"REBOUND {rebound.__version__} direct (basic), N = {n}, f64, 1 thread: {n * n / basic:.3e} interactions/s")
