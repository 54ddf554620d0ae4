/* A scripted Modbus TCP device on libmodbus (Debian's libmodbus-dev), for the hardware
 * adapter's tests and benchmarks: 100 coils, discrete inputs, holding and input registers;
 * modbus_reply answers every standard request, FC 23 included. One client at a time; after a
 * client leaves, the next is accepted.
 *
 *   server [--port N] [--set TABLE ADDRESS VALUE]... [--delay-after N --delay-ms MS]
 *          [--stop-after N] [--exception-after N --exception-code CODE [--exception-fc FC]]
 *          [--quiet]
 *
 * Prints "port N" once listening (port 0 picks a free one), "accept" for each client, then one
 * line per write received, "write holding 0 65531", so a test sees what reached the device.
 * --exception-fc limits the injected exceptions to one function code (e.g. 23: the cycle's
 * read/write is refused, a plain write is not). TABLE is coil, discrete,
 * holding or input. Requests are counted from 1 over the server's life. Debian 12's
 * libmodbus 3.1.6 has wrong modbus_set_float_* helpers on little-endian hosts (fixed in
 * 3.1.7), so no float helper is used here: values are raw registers.
 *
 * Build: cc server.c -I/usr/include/modbus -lmodbus -o server
 */
#include <errno.h>
#include <modbus.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#define SIZE 100

static uint16_t *registers_of(modbus_mapping_t *m, const char *name) {
    if (strcmp(name, "holding") == 0) return m->tab_registers;
    if (strcmp(name, "input") == 0) return m->tab_input_registers;
    return NULL;
}

static void sleep_ms(double ms) {
    struct timespec ts;
    ts.tv_sec = (time_t)(ms / 1000.0);
    ts.tv_nsec = (long)((ms - ts.tv_sec * 1000.0) * 1e6);
    while (nanosleep(&ts, &ts) == -1 && errno == EINTR) {
    }
}

static void print_write(modbus_mapping_t *m, const uint8_t *pdu) {
    int fc = pdu[0];
    int addr, count;
    switch (fc) {
    case 5: /* write single coil */
        addr = (pdu[1] << 8) | pdu[2];
        printf("write coil %d %d\n", addr, m->tab_bits[addr]);
        break;
    case 6: /* write single register */
        addr = (pdu[1] << 8) | pdu[2];
        printf("write holding %d %u\n", addr, m->tab_registers[addr]);
        break;
    case 15: /* write multiple coils */
    case 16: /* write multiple registers */
    case 23: /* read/write multiple: the write part follows the read part */
        if (fc == 23) {
            addr = (pdu[5] << 8) | pdu[6];
            count = (pdu[7] << 8) | pdu[8];
        } else {
            addr = (pdu[1] << 8) | pdu[2];
            count = (pdu[3] << 8) | pdu[4];
        }
        if (addr < 0 || addr + count > SIZE) return;
        printf("write %s %d", fc == 15 ? "coil" : "holding", addr);
        for (int i = 0; i < count; i++)
            printf(" %u", fc == 15 ? m->tab_bits[addr + i] : m->tab_registers[addr + i]);
        printf("\n");
        break;
    default:
        return;
    }
    fflush(stdout);
}

int main(int argc, char **argv) {
    int port = 0, quiet = 0, exception_code = 4, exception_fc = -1;
    long delay_after = -1, stop_after = -1, exception_after = -1;
    double delay_ms = 0;
    modbus_mapping_t *m = modbus_mapping_new(SIZE, SIZE, SIZE, SIZE);
    if (!m) return 1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--port") && i + 1 < argc) port = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--delay-after") && i + 1 < argc) delay_after = atol(argv[++i]);
        else if (!strcmp(argv[i], "--delay-ms") && i + 1 < argc) delay_ms = atof(argv[++i]);
        else if (!strcmp(argv[i], "--stop-after") && i + 1 < argc) stop_after = atol(argv[++i]);
        else if (!strcmp(argv[i], "--exception-after") && i + 1 < argc) exception_after = atol(argv[++i]);
        else if (!strcmp(argv[i], "--exception-code") && i + 1 < argc) exception_code = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--exception-fc") && i + 1 < argc) exception_fc = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--quiet")) quiet = 1;
        else if (!strcmp(argv[i], "--set") && i + 3 < argc) {
            const char *t = argv[++i];
            int a = atoi(argv[++i]);
            long v = atol(argv[++i]);
            if (a < 0 || a >= SIZE) { fprintf(stderr, "--set: address %d outside 0..%d\n", a, SIZE - 1); return 2; }
            if (!strcmp(t, "coil")) m->tab_bits[a] = v != 0;
            else if (!strcmp(t, "discrete")) m->tab_input_bits[a] = v != 0;
            else {
                uint16_t *tab = registers_of(m, t);
                if (!tab) { fprintf(stderr, "--set: unknown table %s\n", t); return 2; }
                tab[a] = (uint16_t)v;
            }
        } else {
            fprintf(stderr, "unknown argument %s\n", argv[i]);
            return 2;
        }
    }
    signal(SIGPIPE, SIG_IGN);
    modbus_t *ctx = modbus_new_tcp("127.0.0.1", port);
    int server = modbus_tcp_listen(ctx, 1);
    if (server == -1) {
        fprintf(stderr, "listen: %s\n", modbus_strerror(errno));
        return 1;
    }
    struct sockaddr_in sa;
    socklen_t len = sizeof sa;
    getsockname(server, (struct sockaddr *)&sa, &len);
    printf("port %d\n", ntohs(sa.sin_port));
    fflush(stdout);
    uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
    long count = 0;
    int header = modbus_get_header_length(ctx);
    for (;;) {
        int client = modbus_tcp_accept(ctx, &server);
        if (client == -1) continue;
        if (!quiet) {
            printf("accept\n");
            fflush(stdout);
        }
        for (;;) {
            int rc = modbus_receive(ctx, query);
            if (rc == 0) continue; /* not for us */
            if (rc == -1) break;   /* the client left */
            count++;
            if (stop_after >= 0 && count > stop_after) continue;
            if (delay_after >= 0 && count > delay_after) sleep_ms(delay_ms);
            if (exception_after >= 0 && count > exception_after &&
                (exception_fc < 0 || query[header] == exception_fc)) {
                modbus_reply_exception(ctx, query, exception_code);
                continue;
            }
            if (modbus_reply(ctx, query, rc, m) == -1) break;
            if (!quiet) print_write(m, query + header);
        }
        close(client);
    }
}
