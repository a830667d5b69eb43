/* Direct-summation gravity in plain C, for a same-run ratio (scripts/peers): the loop every
 * n-body course writes, compiled by gcc -O3 -march=native -ffast-math -fopenmp with 256-bit
 * vectors, which vectorises the inner loop over sources (1/sqrtf becomes rsqrt + one Newton
 * step). N = 16384, f32, best of three, interactions per second. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#define N 16384
static float x[N], y[N], z[N], m[N], ax[N], ay[N], az[N];
int main(void) {
    srand(5);
    for (int i = 0; i < N; i++) {
        x[i] = rand() / (float)RAND_MAX;
        y[i] = rand() / (float)RAND_MAX;
        z[i] = rand() / (float)RAND_MAX;
        m[i] = 1.0f / N;
    }
    double best = 1e30;
    for (int rep = 0; rep < 3; rep++) {
        double t = omp_get_wtime();
#pragma omp parallel for schedule(static)
        for (int i = 0; i < N; i++) {
            float xi = x[i], yi = y[i], zi = z[i], sx = 0, sy = 0, sz = 0;
            for (int j = 0; j < N; j++) {
                float dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
                float r2 = dx * dx + dy * dy + dz * dz + 1e-6f;
                float inv = 1.0f / sqrtf(r2);
                float s = m[j] * inv * inv * inv;
                sx += dx * s;
                sy += dy * s;
                sz += dz * s;
            }
            ax[i] = sx;
            ay[i] = sy;
            az[i] = sz;
        }
        t = omp_get_wtime() - t;
        if (t < best) best = t;
    }
    printf("C kernel (gcc), N = %d, %d threads: %.3e interactions/s (checksum %g)\n", N, omp_get_max_threads(),
           (double)N * N / best, ax[0] + ay[1] + az[2]);
    return 0;
}
