/* The test's board for example.c: the simulator's plant on the other end of
 * a pipe. It reads the initial state and the first encoder counts, then one
 * sensor reading per sample, from standard input, and writes each sample's
 * wheel torques to standard output:
 *
 *   in, first line:  x y theta alpha alpha_dot v theta_dot count_right count_left
 *   in, per sample:  gyro_x gyro_y gyro_z acc_x acc_y acc_z count_right count_left imu_fresh
 *   out, per sample: torque_right torque_left
 *
 * Numbers are written so that they read back exactly (%.17g). */
#include <stdio.h>
#include <stdlib.h>

static double board_gyro[3], board_accelerometer[3];
static long long board_counts[2];
static int board_fresh;

static void read_initial_state(wip_real state[7]) {
  double value[7];
  int k;
  if (scanf("%lf %lf %lf %lf %lf %lf %lf %lld %lld", &value[0], &value[1], &value[2],
            &value[3], &value[4], &value[5], &value[6], &board_counts[0],
            &board_counts[1]) != 9) {
    exit(2);
  }
  for (k = 0; k < 7; k++) {
    state[k] = (wip_real)value[k];
  }
}

/* Reads the next sample's line; zero at the end of the input. */
static int32_t board_running(void) {
  return scanf("%lf %lf %lf %lf %lf %lf %lld %lld %d", &board_gyro[0], &board_gyro[1],
               &board_gyro[2], &board_accelerometer[0], &board_accelerometer[1],
               &board_accelerometer[2], &board_counts[0], &board_counts[1],
               &board_fresh) == 9;
}

static int32_t read_imu(wip_real gyro[3], wip_real accelerometer[3]) {
  int k;
  for (k = 0; k < 3; k++) {
    gyro[k] = (wip_real)board_gyro[k];
    accelerometer[k] = (wip_real)board_accelerometer[k];
  }
  return board_fresh;
}

static void read_encoders(int64_t counts[2]) {
  counts[0] = board_counts[0];
  counts[1] = board_counts[1];
}

static void apply_torques(const wip_real torques[2]) {
  printf("%.17g %.17g\n", (double)torques[0], (double)torques[1]);
  fflush(stdout);
}

static void motors_off(void) {
  printf("0 0\n");
  fflush(stdout);
}
