/* The machine's ceiling for the direct-gravity kernels (scripts/peers): how many 256-bit fused
 * multiply-adds per second it retires, ten independent chains per thread. Each interaction of
 * 8 lanes takes 13 operations of that class (10 with the bare 1/sqrt estimate), so this rate
 * times 8/13 bounds any kernel of that form. */
#include <immintrin.h>
#include <omp.h>
#include <stdio.h>
int main(void) {
    long n = 200000000;
    double best = 1e30;
    float out = 0;
    for (int rep = 0; rep < 3; rep++) {
        double t = omp_get_wtime();
#pragma omp parallel reduction(+ : out)
        {
            __m256 a[10], b = _mm256_set1_ps(0.999999f), c = _mm256_set1_ps(1e-7f);
            for (int k = 0; k < 10; k++) a[k] = _mm256_set1_ps((float)k);
            for (long i = 0; i < n / 10; i++)
                for (int k = 0; k < 10; k++) a[k] = _mm256_fmadd_ps(a[k], b, c);
            for (int k = 0; k < 10; k++) out += a[k][0];
        }
        t = omp_get_wtime() - t;
        if (t < best) best = t;
    }
    double rate = (double)n * omp_get_max_threads() / best;
    printf("FMA ceiling, %d threads: %.3e ymm FMA/s: at most %.3e interactions/s refined (8/13 per FMA), "
           "%.3e with the bare estimate (8/10) (checksum %g)\n",
           omp_get_max_threads(), rate, rate * 8 / 13, rate * 8 / 10, out);
    return 0;
}
