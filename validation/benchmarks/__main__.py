"""`python -m validation.benchmarks`: every benchmark, one after the other."""

from . import bench_ground, bench_kernel, bench_montecarlo, bench_optimal, bench_pitch, bench_qdomain, bench_sim

for bench in (bench_qdomain, bench_pitch, bench_sim, bench_ground, bench_montecarlo, bench_kernel, bench_optimal):
    print(f"== {bench.__name__}", flush=True)
    bench.main()
