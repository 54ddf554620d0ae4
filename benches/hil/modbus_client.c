/* The libmodbus peer of the adapter's cycle request: N back-to-back FC 23 requests (write
 * holding 0, read holding 1..4: the rig emulator's map) against HOST:PORT, each timed with
 * CLOCK_MONOTONIC; prints the median, 99th percentile and maximum in microseconds as JSON.
 *
 *   modbus_client HOST PORT N
 *
 * Build: cc modbus_client.c -I/usr/include/modbus -lmodbus -o modbus_client
 */
#include <errno.h>
#include <modbus.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_us(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec / 1e3;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s HOST PORT N\n", argv[0]);
        return 2;
    }
    int n = atoi(argv[3]);
    modbus_t *ctx = modbus_new_tcp(argv[1], atoi(argv[2]));
    if (!ctx || modbus_connect(ctx) == -1) {
        fprintf(stderr, "connect: %s\n", modbus_strerror(errno));
        return 1;
    }
    double *t = malloc(sizeof(double) * n);
    uint16_t command = 0, measured[4];
    int failed = 0;
    for (int i = 0; i < n; i++) {
        command = (uint16_t)(900 + (i & 1) * 150);
        double start = now_us();
        if (modbus_write_and_read_registers(ctx, 0, 1, &command, 1, 4, measured) != 4) failed++;
        t[i] = now_us() - start;
    }
    qsort(t, n, sizeof(double), cmp);
    double median = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    int rank = (int)(0.99 * n + 0.999999);
    if (rank < 1) rank = 1;
    printf("{\"count\": %d, \"failed\": %d, \"median_us\": %.3f, \"p99_us\": %.3f, \"max_us\": %.3f}\n",
           n, failed, median, t[rank - 1], t[n - 1]);
    modbus_close(ctx);
    modbus_free(ctx);
    return failed != 0;
}
