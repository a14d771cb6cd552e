/* Links the no_std static library and checks that each moving-frame law hovers near m·g. */
#include <math.h>
#include <stdio.h>

int aerobat_nostd_check_thrust(double pole, double *thrust);

int main(void) {
    double thrust[4];
    if (aerobat_nostd_check_thrust(-1.5, thrust) != 0) {
        fprintf(stderr, "nostd-check: design rejected\n");
        return 1;
    }
    const char *names[4] = {"dynamic", "quasi-static", "dynamic+integral", "quasi-static+integral"};
    for (int i = 0; i < 4; i++) {
        printf("nostd-check: %-22s thrust %.12f N\n", names[i], thrust[i]);
        /* m·g = 7.848 N; the states are near the reference, so within 30 %. */
        if (!(fabs(thrust[i] - 7.848) < 0.3 * 7.848)) {
            fprintf(stderr, "nostd-check: %s thrust out of range\n", names[i]);
            return 1;
        }
    }
    return 0;
}
